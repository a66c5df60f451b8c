# cmake -DCOMMAND=<program;args> -DREPORT=<regex> -P expect_report.cmake
# Passes only when the program fails (non-zero exit) and its output matches REPORT: a sanitizer that
# stays silent, or reports without failing the run, fails the test.
execute_process(COMMAND ${COMMAND} RESULT_VARIABLE result OUTPUT_VARIABLE output ERROR_VARIABLE output)
if(result EQUAL 0)
  message(FATAL_ERROR "expected a failing run with a report matching '${REPORT}', but it exited 0:\n${output}")
endif()
if(NOT output MATCHES "${REPORT}")
  message(FATAL_ERROR "the run failed (${result}) without a report matching '${REPORT}':\n${output}")
endif()
message(STATUS "reported as expected (exit ${result}): ${CMAKE_MATCH_0}")
