find_package(Catch2 2.13 REQUIRED)
include(Catch)

# Every test runs on lavapipe with two llvmpipe threads (unless GLINT_DEVICE picks another device).
set(GLINT_TEST_ENVIRONMENT LP_NUM_THREADS=2)

find_path(GLINT_VOLK_SOURCE_DIR volk.c PATHS /usr/include REQUIRED)

# The core tests, built as engines build the core: no exceptions, no RTTI, VK_NO_PROTOTYPES.
add_executable(glint-tests
  main.cpp
  gpu.cpp
  self_test_kernel.cpp
  test_context.cpp
  test_grid_mesh.cpp
  test_volk_host.cpp
  ${GLINT_VOLK_SOURCE_DIR}/volk.c
  resource_ledger.cpp
  test_resource_accounting.cpp
  test_failure_paths.cpp
  test_threads.cpp
)
target_link_libraries(glint-tests PRIVATE glint::glint glint_shaders Catch2::Catch2 ${CMAKE_DL_LIBS})
target_include_directories(glint-tests PRIVATE ${PROJECT_SOURCE_DIR}/lib ${PROJECT_SOURCE_DIR}/shaders)
target_compile_definitions(glint-tests PRIVATE VK_NO_PROTOTYPES CATCH_CONFIG_DISABLE_EXCEPTIONS
                                               GLINT_EXAMPLE_DATA_DIR="${PROJECT_SOURCE_DIR}/examples/data")
target_compile_options(glint-tests PRIVATE $<$<COMPILE_LANGUAGE:CXX>:-fno-exceptions -fno-rtti -Wall -Wextra -Wno-missing-field-initializers>)
catch_discover_tests(glint-tests PROPERTIES ENVIRONMENT "${GLINT_TEST_ENVIRONMENT}" LABELS core)

if(TARGET glint::io)
  # glint::io and the tools parse files and arguments with libraries that use exceptions.
  add_executable(glint-io-tests
    main.cpp
    gpu.cpp
    test_io.cpp
    resource_ledger.cpp
  )
  target_link_libraries(glint-io-tests PRIVATE glint::glint glint::io Catch2::Catch2)
  target_include_directories(glint-io-tests PRIVATE ${PROJECT_SOURCE_DIR}/lib ${PROJECT_SOURCE_DIR}/shaders)
  target_compile_definitions(glint-io-tests PRIVATE GLINT_EXAMPLE_DATA_DIR="${PROJECT_SOURCE_DIR}/examples/data"
                                                    GLINT_TEST_OUTPUT_DIR="${CMAKE_CURRENT_BINARY_DIR}/output")
  file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/output)
  catch_discover_tests(glint-io-tests PROPERTIES ENVIRONMENT "${GLINT_TEST_ENVIRONMENT}" LABELS io)
  # OpenImageIO itself, to write what glint::io does not (tiled files).
  target_link_libraries(glint-io-tests PRIVATE PkgConfig::OpenImageIO)
endif()

# A consumer project links glint, once through the installed package and once with add_subdirectory.
set(GLINT_CONSUMER_DIR ${CMAKE_CURRENT_BINARY_DIR}/consumer)
add_test(NAME install.package
  COMMAND ${CMAKE_COMMAND} --install ${PROJECT_BINARY_DIR} --prefix ${GLINT_CONSUMER_DIR}/prefix)
set_tests_properties(install.package PROPERTIES FIXTURES_SETUP glint_installed LABELS consumer)
add_test(NAME consumer.find_package
  COMMAND ${CMAKE_COMMAND}
    -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/consumer -DBINARY_DIR=${GLINT_CONSUMER_DIR}/find_package
    -DPREFIX=${GLINT_CONSUMER_DIR}/prefix -DMODE=find_package -DGENERATOR=${CMAKE_GENERATOR}
    -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run.cmake)
set_tests_properties(consumer.find_package PROPERTIES FIXTURES_REQUIRED glint_installed LABELS consumer
                     ENVIRONMENT "${GLINT_TEST_ENVIRONMENT}")
add_test(NAME consumer.add_subdirectory
  COMMAND ${CMAKE_COMMAND}
    -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/consumer -DBINARY_DIR=${GLINT_CONSUMER_DIR}/add_subdirectory
    -DGLINT_SOURCE_DIR=${PROJECT_SOURCE_DIR} -DMODE=add_subdirectory -DGENERATOR=${CMAKE_GENERATOR}
    -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run.cmake)
set_tests_properties(consumer.add_subdirectory PROPERTIES LABELS consumer ENVIRONMENT "${GLINT_TEST_ENVIRONMENT}")

# The sanitizer build (GLINT_SANITIZE): every test runs with the sanitizer options and suppressions of
# tests/sanitizers/, and canaries prove that a bug of ours is still reported.
include(${CMAKE_CURRENT_SOURCE_DIR}/sanitizers/sanitizers.cmake)
glint_sanitizer_support(glint-tests)
glint_sanitizer_test_environment(glint-tests)
if(TARGET glint-io-tests)
  glint_sanitizer_support(glint-io-tests)
  glint_sanitizer_test_environment(glint-io-tests)
endif()
if(GLINT_SANITIZE)
  # The consumers link the sanitized libglint.a, so they build with the same compiler and sanitizers
  # (CMake reads CC, CXX, CXXFLAGS and LDFLAGS when it first configures them).
  set_property(TEST consumer.find_package consumer.add_subdirectory APPEND PROPERTY ENVIRONMENT
    ${GLINT_SANITIZER_ENVIRONMENT} CC=${CMAKE_C_COMPILER} CXX=${CMAKE_CXX_COMPILER}
    "CXXFLAGS=-fsanitize=address,undefined -fno-sanitize-recover=undefined" "LDFLAGS=-fsanitize=address,undefined")

  add_executable(glint-sanitizer-canary sanitizers/canary.cpp self_test_kernel.cpp)
  target_link_libraries(glint-sanitizer-canary PRIVATE glint::glint glint_shaders ${CMAKE_DL_LIBS})
  target_include_directories(glint-sanitizer-canary PRIVATE ${PROJECT_SOURCE_DIR}/lib ${PROJECT_SOURCE_DIR}/shaders)
  target_compile_definitions(glint-sanitizer-canary PRIVATE VK_NO_PROTOTYPES)
  target_compile_options(glint-sanitizer-canary PRIVATE -fno-exceptions -fno-rtti)
  glint_sanitizer_support(glint-sanitizer-canary)
  foreach(bug_and_report IN ITEMS
      "heap-buffer-overflow|ERROR: AddressSanitizer: heap-buffer-overflow[^\n]*\n.*canary.cpp"
      "signed-integer-overflow|canary.cpp:[0-9]+:[0-9]+: runtime error: signed integer overflow"
      "leak|ERROR: LeakSanitizer: detected memory leaks.*canary.cpp")
    string(REPLACE "|" ";" pair "${bug_and_report}")
    list(GET pair 0 bug)
    list(GET pair 1 report)
    add_test(NAME sanitizer.canary.${bug}
      COMMAND ${CMAKE_COMMAND} "-DCOMMAND=$<TARGET_FILE:glint-sanitizer-canary>;${bug}" "-DREPORT=${report}"
              -P ${CMAKE_CURRENT_SOURCE_DIR}/sanitizers/expect_report.cmake)
    set_tests_properties(sanitizer.canary.${bug} PROPERTIES LABELS sanitizer
                         ENVIRONMENT "${GLINT_TEST_ENVIRONMENT};${GLINT_SANITIZER_ENVIRONMENT}")
  endforeach()
endif()

# Fuzz targets, their replays (in every build) and their seed corpora: tests/fuzz/README.md.
add_subdirectory(fuzz)

# The tools run as a user runs them (and so under the sanitizers in the sanitizer build).
if(TARGET glint-info)
  add_test(NAME tool.glint-info COMMAND glint-info --validate)
  set_tests_properties(tool.glint-info PROPERTIES LABELS tools PASS_REGULAR_EXPRESSION "glint needs: Vulkan 1\\.3"
                       ENVIRONMENT "${GLINT_TEST_ENVIRONMENT};${GLINT_SANITIZER_ENVIRONMENT}")
  add_test(NAME tool.glint-info.bad-argument COMMAND glint-info --no-such-option)
  set_tests_properties(tool.glint-info.bad-argument PROPERTIES LABELS tools WILL_FAIL TRUE
                       ENVIRONMENT "${GLINT_TEST_ENVIRONMENT};${GLINT_SANITIZER_ENVIRONMENT}")
endif()

# Soak tests: label soak, left out of the quick suite (test preset default) and run by `ctest --preset
# soak` (CI: .ci/reliability). A Catch test tagged [.soak] is hidden from discovery and registered here:
#   add_test(NAME soak.<what> COMMAND glint-tests "[soak]")
#   set_tests_properties(soak.<what> PROPERTIES LABELS soak ENVIRONMENT "${GLINT_TEST_ENVIRONMENT}")
