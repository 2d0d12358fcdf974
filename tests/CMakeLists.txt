# Test layout
#   tests/unit/<name>.cc  GoogleTest executable, run serially     label: unit
#   tests/mpi/<name>.cc   GoogleTest executable, run on 1 and 2 ranks as
#                         <name>.mpirun=1 and <name>.mpirun=2       label: mpi
#                         (<name>_heavy.cc: label heavy instead)
#   verification and regression cases: evar_add_case() below; their named
#                         results in reference/<case>.results, compared by
#                         tools/compare_results.cc (see README.md)
# Default run (scripts/test.sh): every label except "heavy".

# deal.II's configuration does not export mpiexec; find it here.
if(NOT MPIEXEC_EXECUTABLE)
  find_program(MPIEXEC_EXECUTABLE NAMES mpiexec mpirun REQUIRED)
endif()
if(NOT MPIEXEC_NUMPROC_FLAG)
  set(MPIEXEC_NUMPROC_FLAG "-np")
endif()

set(EVAR_MPI_ENV
  "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMPI_MCA_rmaps_base_oversubscribe=1;OMP_NUM_THREADS=1;DEAL_II_NUM_THREADS=1")

add_library(evar_gtest_main OBJECT ${CMAKE_CURRENT_SOURCE_DIR}/gtest_mpi_main.cc)
deal_ii_setup_target(evar_gtest_main)
target_link_libraries(evar_gtest_main GTest::gtest)

function(evar_add_gtest_executable file)
  get_filename_component(_name ${file} NAME_WE)
  add_executable(${_name} ${file} $<TARGET_OBJECTS:evar_gtest_main>)
  deal_ii_setup_target(${_name})
  target_link_libraries(${_name} evar_all GTest::gtest)
  target_compile_definitions(${_name} PRIVATE EVAR_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  set_target_properties(${_name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
endfunction()

file(GLOB _unit_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/*.cc)
foreach(_t ${_unit_tests})
  evar_add_gtest_executable(${_t})
  get_filename_component(_name ${_t} NAME_WE)
  add_test(NAME ${_name} COMMAND ${_name} WORKING_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
  set_tests_properties(${_name} PROPERTIES LABELS "unit" ENVIRONMENT "${EVAR_MPI_ENV}" TIMEOUT 600)
endforeach()

# Plugins defined under tests/plugins/ (a stage and a step observer added
# from outside the libraries, one registration line each).
target_sources(plugin_registry PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/plugins/stretch_stage.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/plugins/top_displacement_observer.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/plugins/release_stage.cc)

file(GLOB _mpi_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/mpi/*.cc)
foreach(_t ${_mpi_tests})
  evar_add_gtest_executable(${_t})
  get_filename_component(_name ${_t} NAME_WE)
  foreach(_np 1 2)
    add_test(NAME ${_name}.mpirun=${_np}
      COMMAND ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} ${_np} --oversubscribe $<TARGET_FILE:${_name}>
      WORKING_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
    # <name>_heavy.cc: finer variants of a case, label "heavy" (not in the default run).
    if(_name MATCHES "_heavy$")
      set(_labels "heavy")
      set(_timeout 3600)
    else()
      set(_labels "mpi")
      set(_timeout 900)
    endif()
    set_tests_properties(${_name}.mpirun=${_np} PROPERTIES LABELS "${_labels}" ENVIRONMENT "${EVAR_MPI_ENV}"
      PROCESSORS ${_np} TIMEOUT ${_timeout})
  endforeach()
endforeach()

# compare_results (tests/tools/compare_results.cc): named quantities of a
# case's CSV output against a reference file; no deal.II, no python.
add_executable(compare_results ${CMAKE_CURRENT_SOURCE_DIR}/tools/compare_results.cc)
target_compile_options(compare_results PRIVATE -Wall -Wextra)
set_target_properties(compare_results PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON
  RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)

# compare_results passes on tools/self_test/pass.results (every selector and
# tolerance once) and must fail, with the cause, on each broken reference in
# tests/tools/self_test/ (a wrong value must never pass silently).
add_test(NAME compare_results_self_test
  COMMAND $<TARGET_FILE:compare_results> ${CMAKE_CURRENT_SOURCE_DIR}/tools/self_test/pass.results
          ${CMAKE_CURRENT_SOURCE_DIR}/tools/self_test)
set_tests_properties(compare_results_self_test PROPERTIES LABELS "regression")
function(evar_add_compare_results_failure name patterns)
  add_test(NAME compare_results_detects_${name}
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/expect_failure.sh "${patterns}"
            $<TARGET_FILE:compare_results> ${CMAKE_CURRENT_SOURCE_DIR}/tools/self_test/fail_${name}.results
            ${CMAKE_CURRENT_SOURCE_DIR}/tools/self_test)
  set_tests_properties(compare_results_detects_${name} PROPERTIES LABELS "regression")
endfunction()
evar_add_compare_results_failure(wrong_value
  "FAIL +sample.csv.step=3, stage=inflate.\\.max_displacement: expected 3.5000001, got 3.5;1 of 2 comparisons FAILED")
evar_add_compare_results_failure(wrong_count "FAIL +sample.csv.count stage=prestress hold.: expected 3, got 2")
evar_add_compare_results_failure(missing_column "no column 'max_displacment' in sample.csv")
evar_add_compare_results_failure(missing_row "no row with stage=inflate,step=7 in sample.csv")
evar_add_compare_results_failure(row_beyond_end "no row 6 in sample.csv .5 rows")
evar_add_compare_results_failure(ambiguous_row "3 rows with stage=inflate in sample.csv")
evar_add_compare_results_failure(missing_file "cannot open .*no_such_output.csv")
evar_add_compare_results_failure(not_a_number "column 'stage' holds 'inflate', not a number")
evar_add_compare_results_failure(nan "FAIL +nan.csv.last.\\.value: expected 1, got nan")
evar_add_compare_results_failure(no_why "fail_no_why.results:3: no 'why' field")
evar_add_compare_results_failure(no_tolerance "fail_no_tolerance.results:3: no tolerance")
evar_add_compare_results_failure(unknown_field "fail_unknown_field.results:3: unknown field 'colum'")
evar_add_compare_results_failure(no_comparison "has no comparison: it would check nothing")
add_test(NAME compare_results_detects_missing_reference
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/expect_failure.sh "cannot open the reference file .*no_such.results"
          $<TARGET_FILE:compare_results> ${CMAKE_CURRENT_SOURCE_DIR}/tools/self_test/no_such.results)
set_tests_properties(compare_results_detects_missing_reference PROPERTIES LABELS "regression")

# A case: an application run on a parameter file with N ranks, in its own
# output directory build/tests/cases/<name>.mpirun=<N>. Extra arguments after
# np are the labels. Three tests (see tests/README.md):
#   <name>.mpirun=<N>.clean    empties the output directory (fixture setup:
#                              the run never leaves stale output to compare)
#   <name>.mpirun=<N>          the run; passes on exit status 0. Fixture
#                              <name>.mpirun=<N>: further checks of its
#                              output set FIXTURES_REQUIRED to it.
#   <name>.mpirun=<N>.results  compare_results on tests/reference/<name>.mpirun=<N>.results
#                              (present for every case; without it the case
#                              checks only the exit status and configuring warns).
file(GLOB _evar_reference_files CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/reference/*.results)
function(evar_add_case name app prm np)
  set(_case ${name}.mpirun=${np})
  set(_dir ${CMAKE_BINARY_DIR}/tests/cases/${_case})
  file(MAKE_DIRECTORY ${_dir})
  add_test(NAME ${_case}.clean
    COMMAND ${CMAKE_COMMAND} -DDIRECTORY=${_dir} -P ${CMAKE_CURRENT_SOURCE_DIR}/tools/empty_directory.cmake)
  set_tests_properties(${_case}.clean PROPERTIES LABELS "${ARGN}" FIXTURES_SETUP ${_case}.clean)
  add_test(NAME ${_case}
    COMMAND ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} ${np} --oversubscribe
            $<TARGET_FILE:${app}> ${prm}
    WORKING_DIRECTORY ${_dir})
  set_tests_properties(${_case} PROPERTIES LABELS "${ARGN}"
    ENVIRONMENT "${EVAR_MPI_ENV}" PROCESSORS ${np} TIMEOUT 900
    FIXTURES_REQUIRED ${_case}.clean FIXTURES_SETUP ${_case})
  set(_reference ${CMAKE_CURRENT_SOURCE_DIR}/reference/${_case}.results)
  if(_reference IN_LIST _evar_reference_files)
    add_test(NAME ${_case}.results
      COMMAND $<TARGET_FILE:compare_results> ${_reference} ${_dir})
    set_tests_properties(${_case}.results PROPERTIES LABELS "${ARGN}" FIXTURES_REQUIRED ${_case} TIMEOUT 60)
  else()
    message(AUTHOR_WARNING "Case ${_case} has no tests/reference/${_case}.results: it checks only the exit "
      "status. See tests/README.md.")
  endif()
endfunction()

include(${CMAKE_CURRENT_SOURCE_DIR}/cases.cmake OPTIONAL)
include(${CMAKE_CURRENT_SOURCE_DIR}/morphing_cases.cmake OPTIONAL)

# The staged EVAR pipeline (tests/pipeline/evar_pipeline.cc): one ctest test
# per gtest case, each under two minutes. The 1-rank six-stage run writes the
# results and the stent diameter profile that the 2-rank run and the direct run
# compare with; the cutback test after a solve writes the state that the one
# before any change compares with.
evar_add_gtest_executable(${CMAKE_CURRENT_SOURCE_DIR}/pipeline/evar_pipeline.cc)
function(evar_add_pipeline_test name filter np)
  add_test(NAME evar_pipeline.${name}.mpirun=${np}
    COMMAND ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} ${np} --oversubscribe $<TARGET_FILE:evar_pipeline>
            --gtest_filter=EvarPipeline.${filter}
    WORKING_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
  set_tests_properties(evar_pipeline.${name}.mpirun=${np} PROPERTIES LABELS "mpi;pipeline"
    ENVIRONMENT "${EVAR_MPI_ENV}" PROCESSORS ${np} TIMEOUT 600 ${ARGN})
endfunction()
evar_add_pipeline_test(six_stages SixStagesOnOneAndTwoRanks 1 FIXTURES_SETUP evar_pipeline_serial)
evar_add_pipeline_test(six_stages SixStagesOnOneAndTwoRanks 2 FIXTURES_REQUIRED evar_pipeline_serial)
evar_add_pipeline_test(direct ContinuationMatchesDirectRun 1 FIXTURES_REQUIRED evar_pipeline_serial)
evar_add_pipeline_test(bend_free BendFreeStentGraftInTheNeckBend 2)
evar_add_pipeline_test(cutback_after CutbackAfterASolve 1 FIXTURES_SETUP evar_pipeline_cutback)
evar_add_pipeline_test(cutback_before CutbackBeforeAnyChange 1 FIXTURES_REQUIRED evar_pipeline_cutback)

# Checkpoint and restart (tests/restart/restart_test.py): the six-stage
# SG-in-tube run uninterrupted on 2 ranks with a checkpoint after every step
# (a fixture); then, in every stage type, a restart from its checkpoint after
# the stage's first step, stopped by SIGTERM to one rank in the next step
# (exit code 3) and compared with the uninterrupted run; in deployment killed
# with SIGKILL and continued from its newest checkpoint to the end (results.csv,
# history.csv and the final fields), to 1e-10: on 2 ranks, and restarted on 1
# rank from the 2-rank checkpoints (and the killed 1-rank run against the same
# restart uninterrupted, both on 1 rank). A checkpoint of another mesh is refused.
# evar with the test observer "test nodal dump" (tests/plugins/nodal_dump_observer.cc).
add_executable(evar_test_plugins ${CMAKE_SOURCE_DIR}/apps/evar.cc ${CMAKE_CURRENT_SOURCE_DIR}/plugins/nodal_dump_observer.cc)
deal_ii_setup_target(evar_test_plugins)
target_link_libraries(evar_test_plugins evar_all)
set_target_properties(evar_test_plugins PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
add_test(NAME restart_reference.mpirun=2
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/restart/restart_test.py reference
          $<TARGET_FILE:evar_test_plugins> ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR}/tests/restart 2)
set_tests_properties(restart_reference.mpirun=2 PROPERTIES LABELS "restart" ENVIRONMENT "${EVAR_MPI_ENV}"
  PROCESSORS 2 TIMEOUT 900 FIXTURES_SETUP restart_reference)
# Written on 1 rank, continued on 2 (each rank reads the writer's file and
# keeps what it owns): from the checkpoint after the first placement step, so
# the restart carries F_p (prestress), the reference shift and enhanced
# parameters (predeformation) and the morphing state, to the end.
add_test(NAME restart_reference.mpirun=1
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/restart/restart_test.py reference
          $<TARGET_FILE:evar_test_plugins> ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR}/tests/restart 1)
set_tests_properties(restart_reference.mpirun=1 PROPERTIES LABELS "restart" ENVIRONMENT "${EVAR_MPI_ENV}"
  PROCESSORS 1 TIMEOUT 900 FIXTURES_SETUP restart_reference_1)
add_test(NAME restart_grow.mpirun=2
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/restart/restart_test.py grow
          $<TARGET_FILE:evar_test_plugins> ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR}/tests/restart 2 1 1e-10 placement)
set_tests_properties(restart_grow.mpirun=2 PROPERTIES LABELS "restart" ENVIRONMENT "${EVAR_MPI_ENV}"
  PROCESSORS 2 TIMEOUT 900 FIXTURES_REQUIRED restart_reference_1)
foreach(_np 2 1)
  set(_tol 1e-10)
  add_test(NAME restart_spots.mpirun=${_np}
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/restart/restart_test.py spots
            $<TARGET_FILE:evar_test_plugins> ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR}/tests/restart ${_np} 2 ${_tol})
  set_tests_properties(restart_spots.mpirun=${_np} PROPERTIES LABELS "restart" ENVIRONMENT "${EVAR_MPI_ENV}"
    PROCESSORS ${_np} TIMEOUT 900 FIXTURES_REQUIRED restart_reference)
endforeach()

# The study report (scripts/study.sh, scripts/report.py, doc/report.md):
# reduced studies of the SG-in-tube case, the report, then checks of its
# figures (curves against the CSV data, renders not blank) and of the report
# without matplotlib/VTK (tests/report/report_test.sh).
add_test(NAME report_sg_in_tube
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/report/report_test.sh $<TARGET_FILE:evar> ${CMAKE_BINARY_DIR}/tests/report_sg_in_tube)
set_tests_properties(report_sg_in_tube PROPERTIES LABELS "report" ENVIRONMENT "${EVAR_MPI_ENV}" PROCESSORS 1
  TIMEOUT 900)

# Which rows the report's continuation curve starts from (a stabilised
# deployment ends in 'deployment equilibrium'; tests/report/report_rows_test.py).
add_test(NAME report_rows COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/report/report_rows_test.py)
set_tests_properties(report_rows PROPERTIES LABELS "report" TIMEOUT 60)

# prm/patient_example.prm end to end (issue 16): its input files written from
# the synthetic reference case, then meshed from them by evar_mesh on 2 ranks
# and the pipeline case checked by evar --parse-only.
add_test(NAME patient_example_mesh.mpirun=2
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_patient_example.sh ${CMAKE_BINARY_DIR} ${CMAKE_SOURCE_DIR}
          ${CMAKE_BINARY_DIR}/tests/patient_example_mesh ${MPIEXEC_EXECUTABLE})
set_tests_properties(patient_example_mesh.mpirun=2 PROPERTIES LABELS "regression;mpi" ENVIRONMENT "${EVAR_MPI_ENV}"
  PROCESSORS 2 TIMEOUT 600)
# The six stages on the vessel from those files (heavy: about 6 minutes).
add_test(NAME patient_example_pipeline.mpirun=2
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_patient_example.sh ${CMAKE_BINARY_DIR} ${CMAKE_SOURCE_DIR}
          ${CMAKE_BINARY_DIR}/tests/patient_example_pipeline ${MPIEXEC_EXECUTABLE} pipeline)
set_tests_properties(patient_example_pipeline.mpirun=2 PROPERTIES LABELS "heavy;mpi;patient" ENVIRONMENT "${EVAR_MPI_ENV}"
  PROCESSORS 2 TIMEOUT 3600)

# An exception on one rank of two ends the job (message once, non-zero exit,
# no hang); on every rank it ends cleanly (modules/core/fatal_error.h).
add_test(NAME fatal_error_on_some_ranks
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/fatal_error_test.sh $<TARGET_FILE:evar> ${CMAKE_SOURCE_DIR})
set_tests_properties(fatal_error_on_some_ranks PROPERTIES LABELS "regression;mpi" ENVIRONMENT "${EVAR_MPI_ENV}"
  PROCESSORS 2 TIMEOUT 900)

# Newton's 'Tangent check' diagnosis: the linearisation defect falls linearly
# along the increment (consistent tangent of follower pressure and finite
# strain) and the printed curvature matches it.
add_test(NAME tangent_check
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/tangent_check_test.sh $<TARGET_FILE:evar> ${CMAKE_SOURCE_DIR})
set_tests_properties(tangent_check PROPERTIES LABELS "regression" TIMEOUT 600)

# 'Nonlinear solver/Predictor = linear': the same equilibrium path as the
# constant predictor, fewer Newton iterations, and the per-stage override.
add_test(NAME predictor
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/predictor_test.sh $<TARGET_FILE:evar> ${CMAKE_SOURCE_DIR})
set_tests_properties(predictor PROPERTIES LABELS "regression" TIMEOUT 600)

# Adaptive steps ('Stage <name>/Step growth limit'): growth after two quick
# steps by 1.5 up to the limit, cutbacks from the stage's own 'Maximum Newton
# iterations', no growth right after a cutback, the same final state.
add_test(NAME adaptive_steps
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/adaptive_steps_test.sh $<TARGET_FILE:evar> ${CMAKE_SOURCE_DIR})
set_tests_properties(adaptive_steps PROPERTIES LABELS "regression" TIMEOUT 600)

# Vessels from surfaces (issue 16): the MULF prestress of the vessel rebuilt
# from the synthetic model's own files against the synthetic model's
# (tests/patient/surface_vessel_prestress.cc; coarse, 2 ranks).
evar_add_gtest_executable(${CMAKE_CURRENT_SOURCE_DIR}/patient/surface_vessel_prestress.cc)
add_test(NAME surface_vessel_prestress.mpirun=2
  COMMAND ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} 2 --oversubscribe $<TARGET_FILE:surface_vessel_prestress>
  WORKING_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
set_tests_properties(surface_vessel_prestress.mpirun=2 PROPERTIES LABELS "mpi;patient"
  ENVIRONMENT "${EVAR_MPI_ENV}" PROCESSORS 2 TIMEOUT 600)
