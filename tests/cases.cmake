# Cases: application runs, bad input, parameter files.

# Every C++ file is formatted with deal.II's .clang-format (clang-format-14).
add_test(NAME format_check COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_format.sh ${CMAKE_SOURCE_DIR})
set_tests_properties(format_check PROPERTIES LABELS "regression")

add_test(NAME parameters_parse_all_prm
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/parse_all_prm.sh ${CMAKE_BINARY_DIR}/bin ${CMAKE_SOURCE_DIR}/prm)
set_tests_properties(parameters_parse_all_prm PROPERTIES LABELS "regression" ENVIRONMENT "${EVAR_MPI_ENV}")

# Bad input stops with a message naming the cause, never a crash.
function(evar_add_bad_input name patterns)
  add_test(NAME bad_input_${name}
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/expect_failure.sh "${patterns}"
            $<TARGET_FILE:evar> ${CMAKE_CURRENT_SOURCE_DIR}/bad_input/${name}.prm
    WORKING_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
  set_tests_properties(bad_input_${name} PROPERTIES LABELS "regression" ENVIRONMENT "${EVAR_MPI_ENV}")
endfunction()
evar_add_bad_input(misspelled_parameter "Outter radius;misspelled_parameter.prm;[Ll]ine <?5")
evar_add_bad_input(out_of_range "Maximum cutbacks;-3;out_of_range.prm")
evar_add_bad_input(missing_mesh_file "does_not_exist.msh;Mesh/File name")
evar_add_bad_input(inverting_load "cutback 3;inverted;after 3 cutbacks;last converged state")
evar_add_bad_input(diverging_iterate "cutback 1: Newton diverged in iteration 0;more than the model's size .4.24 mm.;after 2 cutbacks")
evar_add_bad_input(creeping_step "would go below the smallest step;halved .Maximum cutbacks. = 5 times;last converged state .t = 0.281250.")
# The EVAR stages check their input before the first step (tests/bad_input/*.prm from prm/sg_in_tube.prm).
evar_add_bad_input(landing_outside_vessel "Stage placement/Proximal landing position = 35;outside the vessel")
evar_add_bad_input(crimp_does_not_clear
  "Stage placement/Crimped diameter: the crimped SG does not clear the lumen;smallest clearance.*at arc length")
evar_add_bad_input(oversizing_cuts_sac "Stage continuation/Final oversizing = 0.5;would cut the sac lumen or the ILT")
evar_add_bad_input(deployment_before_placement "Stage deployment .deployment. needs a placement stage before it")
add_test(NAME bad_input_missing_parameter_file
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/expect_failure.sh "no_such_case.prm;Cannot open"
          $<TARGET_FILE:evar> no_such_case.prm)
set_tests_properties(bad_input_missing_parameter_file PROPERTIES LABELS "regression")

# Hostile input (issue 15, item 6; tests/hostile_input/): a table of bad
# inputs (prm, Gmsh mesh, CSV, memory), each rejected with exit 1 and a
# message naming the parameter, file or line; and a seeded fuzz test of 520
# mutated inputs through 'evar --check' (no crash, no hang, benign ones
# accepted, messages naming the mutated file or entry).
add_test(NAME hostile_input_table
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/hostile_input/bad_input_table.py $<TARGET_FILE:evar>)
set_tests_properties(hostile_input_table PROPERTIES LABELS "regression" ENVIRONMENT "${EVAR_MPI_ENV}" TIMEOUT 600)
add_test(NAME hostile_input_fuzz
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/hostile_input/fuzz_input.py $<TARGET_FILE:evar>
          --seed 20261221 --cases 520)
set_tests_properties(hostile_input_fuzz PROPERTIES LABELS "regression" ENVIRONMENT "${EVAR_MPI_ENV}" TIMEOUT 300)

# The default case (scripts/run.sh) on 2 ranks.
evar_add_case(default_case evar ${CMAKE_SOURCE_DIR}/prm/default.prm 2 regression mpi)

# evar_mesh on the coarse preset, 2 ranks: builds all bodies into a
# parallel::distributed::Triangulation and writes pvtu + mesh_stats.csv (the
# numbers are checked in tests/unit/mesh_presets.cc and tests/mpi/mesh_parallel.cc).
evar_add_case(mesh_demo evar_mesh ${CMAKE_SOURCE_DIR}/prm/demo.prm 2 regression mpi)
# The published resolution; a few seconds, so it is part of the default set.
evar_add_case(mesh_paper evar_mesh ${CMAKE_SOURCE_DIR}/prm/paper.prm 2 regression mpi)

# MULF of the synthetic AAA with tissue springs (about 90 s on 2 ranks): not in
# the default set; run with ctest -L heavy.
evar_add_case(vessel_prestress evar ${CMAKE_SOURCE_DIR}/prm/vessel_prestress.prm 2 heavy)
