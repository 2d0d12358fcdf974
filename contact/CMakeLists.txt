# The contact library: every source listed (no globbing). The mortar
# interface (surfaces, search, master exchange, penalty scaling) and its two
# couplings, mortar tying and mortar contact.
evar_add_library(contact
  mortar_interface.cc
  mortar_tying.cc
  mortar_contact.cc
)
