# The morphing library: every source listed (no globbing).
evar_add_library(morphing
  arc_line_curve.cc
  continuation_stage.cc
  control_curve.cc
  curve_frames.cc
  deployment_stage.cc
  morpher.cc
  morphing_operator.cc
  morphing_schedule.cc
  placement_stage.cc
  predeformation_stage.cc
  pressure_switch_stage.cc
  self_intersection_guard.cc
  stent_graft_stage_tools.cc
  tube_demonstrator.cc
  tube_mesh.cc
)
