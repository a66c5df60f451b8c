# Fuzz targets (see README.md). Each target is a LLVMFuzzerTestOneInput in one .cpp, compiled once (an
# object library) and linked into:
# - always, with replay_main.cpp, glint-fuzz-replay-<target>: the test fuzz.<target>.replay runs it on
#   regressions/<target>/ (every input that once made a fuzzer fail) and corpus/<target>/ (the seeds);
# - with GLINT_BUILD_FUZZERS (the sanitize preset: clang, -fsanitize=fuzzer,address,undefined),
#   glint-fuzz-<target>: the test fuzz.<target> (label fuzz) fuzzes it for GLINT_FUZZ_SECONDS. That build
#   compiles everything with libFuzzer's coverage (-fsanitize=fuzzer-no-link, the top-level CMakeLists);
#   the replay links the same objects without libFuzzer, its coverage calls taken by the sanitizer
#   runtime's no-op defaults.
#
# glint_add_fuzz_target(<target> SOURCES <files> [LIBRARIES <targets>] [INCLUDE_DIRECTORIES <dirs>]
#                       [COMPILE_OPTIONS <options>])
set(GLINT_FUZZ_SECONDS 20 CACHE STRING "How long each fuzz.<target> test fuzzes, in seconds")
if(GLINT_BUILD_FUZZERS)
  add_custom_target(glint-fuzzers)
endif()

# replay_main.cpp, compiled once for every replay.
add_library(glint_fuzz_replay_main OBJECT replay_main.cpp)
target_compile_options(glint_fuzz_replay_main PRIVATE -Wall -Wextra)
target_compile_features(glint_fuzz_replay_main PRIVATE cxx_std_20)

function(glint_add_fuzz_target target)
  cmake_parse_arguments(PARSE_ARGV 1 arg "" "" "SOURCES;LIBRARIES;INCLUDE_DIRECTORIES;COMPILE_OPTIONS;FUZZER_OPTIONS")
  set(corpus ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${target})
  set(regressions ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${target})
  set(environment ${GLINT_TEST_ENVIRONMENT} ${GLINT_SANITIZER_ENVIRONMENT})

  set(objects glint-fuzz-objects-${target})
  add_library(${objects} OBJECT ${arg_SOURCES})
  target_link_libraries(${objects} PUBLIC ${arg_LIBRARIES})
  target_include_directories(${objects} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${arg_INCLUDE_DIRECTORIES})
  target_compile_options(${objects} PRIVATE -Wall -Wextra ${arg_COMPILE_OPTIONS})
  target_compile_features(${objects} PRIVATE cxx_std_20)

  set(replay glint-fuzz-replay-${target})
  add_executable(${replay})
  target_link_libraries(${replay} PRIVATE ${objects} glint_fuzz_replay_main)
  glint_sanitizer_support(${replay})
  add_test(NAME fuzz.${target}.replay COMMAND ${replay} ${regressions} ${corpus})
  set_tests_properties(fuzz.${target}.replay PROPERTIES LABELS fuzz-replay ENVIRONMENT "${environment}")

  if(GLINT_BUILD_FUZZERS)
    set(fuzzer glint-fuzz-${target})
    add_executable(${fuzzer})
    target_link_libraries(${fuzzer} PRIVATE ${objects})
    target_link_options(${fuzzer} PRIVATE -fsanitize=fuzzer)
    glint_sanitizer_support(${fuzzer})
    add_dependencies(glint-fuzzers ${fuzzer})
    add_test(NAME fuzz.${target}
      COMMAND ${CMAKE_COMMAND} -DFUZZER=$<TARGET_FILE:${fuzzer}> -DTARGET=${target} -DSECONDS=${GLINT_FUZZ_SECONDS}
              -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/${target} -DCORPUS=${corpus} -DREGRESSIONS=${regressions}
              "-DOPTIONS=${arg_FUZZER_OPTIONS}"
              -P ${CMAKE_CURRENT_SOURCE_DIR}/run_fuzzer.cmake)
    math(EXPR timeout "${GLINT_FUZZ_SECONDS} * 3 + 60")
    set_tests_properties(fuzz.${target} PROPERTIES LABELS fuzz ENVIRONMENT "${environment}" TIMEOUT ${timeout})
  endif()
endfunction()

# Description validation: the template for the description fuzzers (WaveSimDesc, the LUT and mip descriptions).
glint_add_fuzz_target(grid_mesh SOURCES fuzz_grid_mesh.cpp LIBRARIES glint::glint
                      COMPILE_OPTIONS -fno-exceptions -fno-rtti)

# WaveSimDesc, SpecularLutDesc and ToksvigMipGeneratorDesc through each object's create, on lavapipe.
# libFuzzer's check for leaks after each input is off for this target: lavapipe keeps a 48-byte block of
# a pipeline where LeakSanitizer cannot see a pointer to it between inputs, and frees it with the device
# (the replay, fuzz.descriptions.replay, reports no leak at exit in the sanitizer build). What glint
# itself creates is counted by tests/test_resource_accounting.cpp and test_failure_paths.cpp.
glint_add_fuzz_target(descriptions SOURCES fuzz_descriptions.cpp LIBRARIES glint::glint
                      COMPILE_OPTIONS -fno-exceptions -fno-rtti -Wno-missing-field-initializers
                      FUZZER_OPTIONS -detect_leaks=0)

if(TARGET glint::io)
  glint_add_fuzz_target(image_files SOURCES fuzz_image_files.cpp LIBRARIES glint::io PkgConfig::OpenImageIO)
endif()

if(GLINT_BUILD_EXAMPLES)
  glint_add_fuzz_target(tool_arguments SOURCES fuzz_tool_arguments.cpp LIBRARIES glint_tool_options)
endif()

# Writes the seed corpora (small real files made with glint::io, and argument lists):
#   glint-fuzz-make-seeds tests/fuzz/corpus
if(GLINT_BUILD_FUZZERS AND TARGET glint::io)
  add_executable(glint-fuzz-make-seeds make_seeds.cpp)
  target_link_libraries(glint-fuzz-make-seeds PRIVATE glint::io)
endif()
