# Cases of the morphing module (kept out of cases.cmake so that branches
# merge without conflicts).

# Tube demonstrator (METHOD section 2, verification property): the run; its
# torsion.csv values are compared by tube_demonstrator.mpirun=1.results
# (tests/reference/), and a check that its tube and marker series exist and
# are complete.
evar_add_case(tube_demonstrator tube_demonstrator
  ${CMAKE_SOURCE_DIR}/prm/tube_demonstrator.prm 1 verification)
add_test(NAME tube_demonstrator_output_check
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_tube_demonstrator.sh
          ${CMAKE_BINARY_DIR}/tests/cases/tube_demonstrator.mpirun=1/tube_demonstrator_output)
set_tests_properties(tube_demonstrator_output_check PROPERTIES
  LABELS "verification" FIXTURES_REQUIRED tube_demonstrator.mpirun=1)
