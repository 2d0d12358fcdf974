# cmake -DDIRECTORY=<dir> -P empty_directory.cmake: removes <dir> with all it
# holds and creates it again, empty (a case's output directory before the run,
# so that its results are never compared on the output of an earlier run).
if(NOT DIRECTORY)
  message(FATAL_ERROR "empty_directory.cmake: no -DDIRECTORY=<dir>")
endif()
file(REMOVE_RECURSE "${DIRECTORY}")
file(MAKE_DIRECTORY "${DIRECTORY}")
