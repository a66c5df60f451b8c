# Included by the run_expect_*.cmake scripts: sets `command` to the arguments after "--" on the
# `cmake -P script.cmake -- <tool> <arguments>...` command line.
set(command)
set(collecting OFF)
math(EXPR last "${CMAKE_ARGC} - 1")
foreach(i RANGE ${last})
  if(collecting)
    list(APPEND command "${CMAKE_ARGV${i}}")
  elseif(CMAKE_ARGV${i} STREQUAL "--")
    set(collecting ON)
  endif()
endforeach()
