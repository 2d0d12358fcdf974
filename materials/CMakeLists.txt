# The materials library: every source listed (no globbing).
evar_add_library(materials
  blended_wall.cc
  calcification.cc
  compressible_neo_hooke.cc
  field_provider_registrations.cc
  gasser_ilt.cc
  holzapfel_gasser_ogden.cc
  material_field_providers.cc
  raghavan_vorp.cc
  vessel_centreline.cc
)
