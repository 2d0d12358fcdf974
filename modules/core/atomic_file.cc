#include <deal.II/base/exceptions.h>

#include <modules/core/atomic_file.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iostream>

namespace evar
{
  using namespace dealii;

  AtomicFile::AtomicFile(const std::string &p, const Mode mode)
    : path(p)
  {
    if (mode == append)
      {
        std::ifstream in(path, std::ios::binary);
        if (in)
          *this << in.rdbuf();
        clear(); // an empty file sets failbit on the insertion
      }
  }

  void
  AtomicFile::write(const std::string &path, const std::string &text)
  {
    const std::string tmp = path + ".tmp";
    {
      std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
      out << text;
      out.flush();
      AssertThrow(out.good(),
                  ExcMessage(
                    "Output: cannot write '" + tmp + "' (" +
                    std::strerror(errno) +
                    "): check the output directory and the free disk space."));
    }
    AssertThrow(std::rename(tmp.c_str(), path.c_str()) == 0,
                ExcMessage("Output: cannot rename '" + tmp + "' to '" + path +
                           "' (" + std::strerror(errno) + ")."));
  }

  void
  AtomicFile::commit()
  {
    if (committed)
      return;
    committed = true;
    write(path, str());
  }

  AtomicFile::~AtomicFile()
  {
    try
      {
        commit();
      }
    catch (const std::exception &e)
      {
        std::cerr << "evar: warning: " << e.what() << std::endl;
      }
  }
} // namespace evar
