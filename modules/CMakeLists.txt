# The core library (modules/): one target, sources by concern.
# core: system, state, loads, constraints, output, plugin interfaces
# elements: element kernels; geometry: meshes and ids; solver: Newton, stages
evar_add_library(modules
  core/atomic_file.cc
  core/boundary_load.cc
  core/checkpoint.cc
  core/cell_kernel.cc
  core/dirichlet_conditions.cc
  core/fatal_error.cc
  core/distributed_quantile.cc
  core/geometry_ids.cc
  core/material_law.cc
  core/output_writer.cc
  core/parameter_tools.cc
  core/point_csv.cc
  core/ring_fit.cc
  core/solid_system.cc
  core/surface_measures.cc
  elements/displacement_kernel.cc
  elements/eas_kernel.cc
  elements/fbar_kernel.cc
  elements/solid_shell_kernel.cc
  geometry/centreline.cc
  geometry/coarse_mesh.cc
  geometry/gmsh_import.cc
  geometry/hounsfield_field.cc
  geometry/image_hounsfield_field.cc
  geometry/input_files.cc
  geometry/mesh_generator.cc
  geometry/mesh_statistics.cc
  geometry/model_geometry.cc
  geometry/polyline.cc
  geometry/ring_mesh.cc
  geometry/stent_graft_mesh.cc
  geometry/straight_tube_vessel.cc
  geometry/surface_vessel.cc
  geometry/synthetic_aaa.cc
  geometry/triangle_surface.cc
  geometry/vessel_geometry.cc
  geometry/vessel_surface_export.cc
  solver/equilibrium_stage.cc
  solver/fixation_observer.cc
  solver/history_observer.cc
  solver/linear_solver.cc
  solver/newton_solver.cc
  solver/prestress_stage.cc
  solver/results_observer.cc
  solver/simulation.cc
  solver/simulation_checkpoint.cc
  solver/step_timing.cc
  solver/solution_observer.cc
  solver/stent_graft_rings_observer.cc
  solver/vessel_slices_observer.cc
  solver/vessel_stress_observer.cc
)
# Eigen (header-only): the fixed-size local algebra of the enhanced element
# kernels, whose analytic tangents use it; only those sources see it.
get_target_property(_eigen_include Eigen3::Eigen INTERFACE_INCLUDE_DIRECTORIES)
set_property(SOURCE elements/eas_kernel.cc elements/fbar_kernel.cc
  elements/solid_shell_kernel.cc
  APPEND PROPERTY INCLUDE_DIRECTORIES ${_eigen_include})
