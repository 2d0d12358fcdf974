# The contact library: every source listed (no globbing).
evar_add_library(contact
  mortar_coupling.cc
)
