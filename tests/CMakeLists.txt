# Test layout
#   tests/unit/<name>.cc  GoogleTest executable, run serially     label: unit
#   tests/mpi/<name>.cc   GoogleTest executable, run on 1 and 2 ranks as
#                         <name>.mpirun=1 and <name>.mpirun=2       label: mpi
#                         (<name>_heavy.cc: label heavy instead)
#   verification and regression cases: evar_add_case() below.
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
  ${CMAKE_CURRENT_SOURCE_DIR}/plugins/top_displacement_observer.cc)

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

# A case: an application run on a parameter file with N ranks, in its own
# output directory. Extra arguments after LABELS are the labels.
function(evar_add_case name app prm np)
  set(_dir ${CMAKE_BINARY_DIR}/tests/cases/${name}.mpirun=${np})
  file(MAKE_DIRECTORY ${_dir})
  add_test(NAME ${name}.mpirun=${np}
    COMMAND ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} ${np} --oversubscribe
            $<TARGET_FILE:${app}> ${prm}
    WORKING_DIRECTORY ${_dir})
  set_tests_properties(${name}.mpirun=${np} PROPERTIES LABELS "${ARGN}"
    ENVIRONMENT "${EVAR_MPI_ENV}" PROCESSORS ${np} TIMEOUT 900)
endfunction()

include(${CMAKE_CURRENT_SOURCE_DIR}/cases.cmake OPTIONAL)
include(${CMAKE_CURRENT_SOURCE_DIR}/morphing_cases.cmake OPTIONAL)
