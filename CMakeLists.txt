cmake_minimum_required(VERSION 3.16)

find_package(deal.II 9.4 REQUIRED
  HINTS ${DEAL_II_DIR} $ENV{DEAL_II_DIR} /usr/share/cmake/deal.II)

foreach(_feature TRILINOS P4EST MPI)
  if(NOT DEAL_II_WITH_${_feature})
    message(FATAL_ERROR
      "\nevar needs deal.II configured with ${_feature} (DEAL_II_WITH_${_feature}=ON).\n"
      "The deal.II found at ${DEAL_II_PATH} lacks it. Install Debian's libdeal.ii-dev "
      "(scripts/setup.sh does) or point DEAL_II_DIR to a deal.II built with it.\n")
  endif()
endforeach()
if(NOT DEAL_II_TRILINOS_WITH_SACADO)
  message(FATAL_ERROR "evar needs deal.II's Trilinos with Sacado (automatic differentiation checks of tangents).")
endif()

deal_ii_initialize_cached_variables()
project(evar CXX)

set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

find_package(GTest REQUIRED)
find_package(benchmark QUIET)
find_package(Boost REQUIRED)
# Fixed-size dense local algebra of the element kernels (modules/elements).
find_package(Eigen3 3.3 REQUIRED NO_MODULE)

option(EVAR_WERROR "Treat warnings as errors" OFF)

# A library of one top-level directory, from the source list in its own
# CMakeLists.txt; SHARED so self-registering plugins (static registration
# objects) are never dropped.
function(evar_add_library name)
  add_library(${name} SHARED ${ARGN})
  target_include_directories(${name} PUBLIC ${CMAKE_SOURCE_DIR})
  deal_ii_setup_target(${name})
  target_compile_options(${name} PRIVATE -Wall -Wextra -Wno-unused-parameter)
  set_target_properties(${name} PROPERTIES OUTPUT_NAME evar_${name})
endfunction()

# Dependency direction: modules <- materials, contact, morphing <- apps.
add_subdirectory(modules)

# Plugins register themselves from static objects: keep every plugin library
# on the link line even when no symbol of it is referenced.
add_library(evar_all INTERFACE)
target_link_libraries(evar_all INTERFACE modules)
target_link_options(evar_all INTERFACE "LINKER:--no-as-needed")
foreach(_plugin materials contact morphing)
  add_subdirectory(${_plugin})
  target_link_libraries(${_plugin} modules)
  target_link_libraries(evar_all INTERFACE ${_plugin})
endforeach()

add_subdirectory(apps)

enable_testing()
add_subdirectory(tests)

if(benchmark_FOUND)
  add_subdirectory(benchmarks)
endif()
