#pragma once
// The order in which the test plugins' hooks ran.
#include <string>
#include <vector>

namespace evar::test_plugins
{
  inline std::vector<std::string> &
  log()
  {
    static std::vector<std::string> l;
    return l;
  }
} // namespace evar::test_plugins
