// Heavy variant of contact_hertz.cc (ctest label "heavy", not in the default
// run): the refinement study one level finer, h = a/16, a/32, a/64.
#define EVAR_HERTZ_FIRST_LEVEL 1
#include "contact_hertz.cc"
