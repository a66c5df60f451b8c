# Runs a tool that must write files: removes them first (a build tree keeps the last run's), runs the
# tool, and fails unless it exits 0 and wrote every one of them again.
# cmake "-DFILES=<file>;<file>..." -P run_expect_files.cmake -- <tool> <arguments>...
include(${CMAKE_CURRENT_LIST_DIR}/command_after_dashes.cmake)
file(REMOVE ${FILES})
execute_process(COMMAND ${command} RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "exit code ${rc}")
endif()
foreach(file IN LISTS FILES)
  if(NOT EXISTS "${file}")
    message(FATAL_ERROR "exit code 0, but ${file} was not written")
  endif()
endforeach()
