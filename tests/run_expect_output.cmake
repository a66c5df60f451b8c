# Runs a tool that must succeed: exit code 0 and stdout matching EXPECT. Prints stdout and stderr, so that
# a test's FAIL_REGULAR_EXPRESSION (validation messages) still sees them. Unlike CTest's own
# PASS_REGULAR_EXPRESSION, a non-zero exit (a later failure, a sanitizer's report) fails the test.
# cmake -DEXPECT=<regex> -P run_expect_output.cmake -- <tool> <arguments>...
include(${CMAKE_CURRENT_LIST_DIR}/command_after_dashes.cmake)
execute_process(COMMAND ${command} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
message("${out}${err}")
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "expected exit code 0, got ${rc}")
endif()
if(NOT out MATCHES "${EXPECT}")
  message(FATAL_ERROR "stdout does not match '${EXPECT}'")
endif()
