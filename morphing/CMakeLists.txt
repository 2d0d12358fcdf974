# The morphing library: every source listed (no globbing).
evar_add_library(morphing
  arc_line_curve.cc
  control_curve.cc
  curve_frames.cc
  morpher.cc
  morphing_operator.cc
  morphing_schedule.cc
  self_intersection_guard.cc
  tube_demonstrator.cc
  tube_mesh.cc
)
