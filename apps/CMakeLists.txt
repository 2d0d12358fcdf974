# Thin executables (lethe's applications/): read a parameter file, build, run.
foreach(_name evar evar_mesh tube_demonstrator)
  add_executable(${_name} ${_name}.cc)
  deal_ii_setup_target(${_name})
  target_link_libraries(${_name} evar_all)
  set_target_properties(${_name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
endforeach()
