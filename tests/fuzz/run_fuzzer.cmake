# cmake -DFUZZER= -DTARGET= -DSECONDS= -DWORK_DIR= -DCORPUS= -DREGRESSIONS= -P run_fuzzer.cmake
# Fuzzes one target for SECONDS, starting from its seeds and regressions; new inputs go to
# WORK_DIR/corpus (the build tree), never into the source tree. On a failure, says what to do with the
# input libFuzzer kept. An input that runs for 30 s counts as a hang: generous, because under the
# sanitizers a corrupt EXR header can make OpenEXR allocate 2 GiB (2 s here), and CI machines are shared.
file(REMOVE_RECURSE ${WORK_DIR}/artifacts)
file(MAKE_DIRECTORY ${WORK_DIR}/corpus ${WORK_DIR}/artifacts)
set(inputs ${WORK_DIR}/corpus ${CORPUS})
if(EXISTS ${REGRESSIONS})
  list(APPEND inputs ${REGRESSIONS})
endif()
execute_process(
  COMMAND ${FUZZER} ${OPTIONS} -max_total_time=${SECONDS} -rss_limit_mb=2048 -malloc_limit_mb=2048 -timeout=30
          -print_final_stats=1 -artifact_prefix=${WORK_DIR}/artifacts/ ${inputs}
  RESULT_VARIABLE result)
if(NOT result EQUAL 0)
  file(GLOB artifacts ${WORK_DIR}/artifacts/*)
  string(REPLACE ";" "\n  " artifacts "${artifacts}")
  message(FATAL_ERROR "fuzz target '${TARGET}' failed (exit ${result}). The input that made it fail:\n  ${artifacts}\n"
                      "Copy it into tests/fuzz/regressions/${TARGET}/ (fuzz.${TARGET}.replay then runs it in every "
                      "build), and fix the bug.")
endif()
