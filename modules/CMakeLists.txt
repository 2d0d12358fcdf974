# The core library (modules/): one target, sources by concern.
# core: system, state, loads, constraints, output, plugin interfaces
# elements: element kernels; geometry: meshes and ids; solver: Newton, stages
evar_add_library(modules
  core/boundary_load.cc
  core/cell_kernel.cc
  core/dirichlet_conditions.cc
  core/geometry_ids.cc
  core/material_law.cc
  core/output_writer.cc
  core/parameter_tools.cc
  core/point_csv.cc
  core/solid_system.cc
  elements/displacement_kernel.cc
  elements/eas_kernel.cc
  elements/fbar_kernel.cc
  elements/solid_shell_kernel.cc
  geometry/centreline.cc
  geometry/coarse_mesh.cc
  geometry/gmsh_import.cc
  geometry/hounsfield_field.cc
  geometry/mesh_generator.cc
  geometry/mesh_statistics.cc
  geometry/model_geometry.cc
  geometry/polyline.cc
  geometry/stent_graft_mesh.cc
  geometry/straight_tube_vessel.cc
  geometry/synthetic_aaa.cc
  solver/equilibrium_stage.cc
  solver/history_observer.cc
  solver/linear_solver.cc
  solver/newton_solver.cc
  solver/prestress_stage.cc
  solver/results_observer.cc
  solver/simulation.cc
  solver/solution_observer.cc
)
