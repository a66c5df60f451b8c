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
  test_volk_host.cpp
  test_toksvig_mips.cpp
  toksvig_test_support.cpp
  ${GLINT_VOLK_SOURCE_DIR}/volk.c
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
  )
  # Normal-map files and the Toksvig chain on the real maps; the tests write odd files with OpenImageIO.
  target_sources(glint-io-tests PRIVATE test_normal_map_files.cpp test_toksvig_real_maps.cpp toksvig_test_support.cpp)
  target_link_libraries(glint-io-tests PRIVATE PkgConfig::OpenImageIO)
  target_link_libraries(glint-io-tests PRIVATE glint::glint glint::io Catch2::Catch2)
  target_include_directories(glint-io-tests PRIVATE ${PROJECT_SOURCE_DIR}/lib ${PROJECT_SOURCE_DIR}/shaders)
  target_compile_definitions(glint-io-tests PRIVATE GLINT_EXAMPLE_DATA_DIR="${PROJECT_SOURCE_DIR}/examples/data"
                                                    GLINT_TEST_OUTPUT_DIR="${CMAKE_CURRENT_BINARY_DIR}/output")
  file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/output)
  catch_discover_tests(glint-io-tests PROPERTIES ENVIRONMENT "${GLINT_TEST_ENVIRONMENT}" LABELS io)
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

# glint-bake mips on the real maps (GPU with validation, CPU reference, both GPU paths), and its errors:
# one line on stderr and a non-zero exit. Outputs go to the build tree.
if(TARGET glint-bake)
  set(GLINT_BAKE_OUT ${CMAKE_CURRENT_BINARY_DIR}/output/bake)
  set(GLINT_NORMALS ${PROJECT_SOURCE_DIR}/examples/data/normals)
  file(MAKE_DIRECTORY ${GLINT_BAKE_OUT})
  # glint_bake_test(<name> success|failure [OUTPUTS files...] ARGS args...)
  function(glint_bake_test name expect)
    cmake_parse_arguments(ARG "" "" "OUTPUTS;ARGS" ${ARGN})
    list(JOIN ARG_ARGS "|" args)
    list(JOIN ARG_OUTPUTS "|" outputs)
    add_test(NAME tools.bake_mips.${name}
      COMMAND ${CMAKE_COMMAND} -DTOOL=$<TARGET_FILE:glint-bake> "-DARGS=${args}" "-DOUTPUTS=${outputs}"
              -DEXPECT=${expect} -P ${CMAKE_CURRENT_SOURCE_DIR}/run_tool.cmake)
    set_tests_properties(tools.bake_mips.${name} PROPERTIES LABELS tools ENVIRONMENT "${GLINT_TEST_ENVIRONMENT}")
  endfunction()
  glint_bake_test(help success ARGS mips --help)
  glint_bake_test(gpu success OUTPUTS ${GLINT_BAKE_OUT}/0001.exr ${GLINT_BAKE_OUT}/0001_alpha.exr
    ARGS mips ${GLINT_NORMALS}/pmndrs_normals_0001.png --out ${GLINT_BAKE_OUT}/0001.exr --exponent 64
         --roughness ${GLINT_BAKE_OUT}/0001_alpha.exr --base-roughness 0.3 --validate)
  glint_bake_test(gpu_per_level success OUTPUTS ${GLINT_BAKE_OUT}/0020.exr ${GLINT_BAKE_OUT}/0020_alpha.exr
    ARGS mips ${GLINT_NORMALS}/pmndrs_normals_0020.png --out ${GLINT_BAKE_OUT}/0020.exr --path per-level
         --green directx --no-renormalize --roughness ${GLINT_BAKE_OUT}/0020_alpha.exr
         --roughness-map ${GLINT_NORMALS}/pmndrs_normals_0008.png --roughness-channel 2 --validate)
  glint_bake_test(cpu success OUTPUTS ${GLINT_BAKE_OUT}/0007_cpu.exr ${GLINT_BAKE_OUT}/0007_cpu_alpha.exr
    ARGS mips ${GLINT_NORMALS}/pmndrs_normals_0007.png --out ${GLINT_BAKE_OUT}/0007_cpu.exr --cpu --exponent 32
         --roughness ${GLINT_BAKE_OUT}/0007_cpu_alpha.exr --base-roughness 0.5 --quiet)
  glint_bake_test(missing_input failure ARGS mips ${GLINT_BAKE_OUT}/no_such_map.png --out ${GLINT_BAKE_OUT}/x.exr)
  glint_bake_test(not_an_image failure ARGS mips ${GLINT_NORMALS}/README.md --out ${GLINT_BAKE_OUT}/x.exr)
  glint_bake_test(bad_encoding failure ARGS mips ${GLINT_NORMALS}/pmndrs_normals_0001.png --out x.exr --encoding rgb9)
  glint_bake_test(unsuited_encoding failure
    ARGS mips ${GLINT_NORMALS}/pmndrs_normals_0001.png --out ${GLINT_BAKE_OUT}/x.exr --encoding rg16)
  glint_bake_test(roughness_without_base failure
    ARGS mips ${GLINT_NORMALS}/pmndrs_normals_0001.png --out ${GLINT_BAKE_OUT}/x.exr --roughness ${GLINT_BAKE_OUT}/r.exr)
  glint_bake_test(no_subcommand failure ARGS --out x.exr)
endif()
