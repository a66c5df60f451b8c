find_package(Catch2 2.13 REQUIRED)
include(Catch)

# Every test runs on lavapipe with two llvmpipe threads (unless GLINT_DEVICE picks another device).
set(GLINT_TEST_ENVIRONMENT LP_NUM_THREADS=2)

find_path(GLINT_VOLK_SOURCE_DIR volk.c PATHS /usr/include REQUIRED)

# The Catch2 runner (main.cpp), compiled once for both test binaries. Catch2 2.13 is header-only and
# the runner compiles all of it: about a minute at -O2 here, under half that at -O0. The tests
# themselves keep the build type's flags. In the sanitizer build the runner is also left uninstrumented:
# that is Catch2's code, and the sanitizers' and libFuzzer's instrumentation of it took its compile
# from 19 s to 46 s. The allocator and the leak check are the whole process's all the same. Both
# binaries use Catch2 without exceptions (CATCH_CONFIG_DISABLE_EXCEPTIONS), as the core is built, so
# that one runner serves both. It keeps RTTI, which Catch2 never uses: glint-io-tests (RTTI on) needs
# the typeinfo of Catch2's interfaces, and glint-tests (RTTI off) ignores it.
add_library(glint_test_runner OBJECT main.cpp)
target_link_libraries(glint_test_runner PUBLIC Catch2::Catch2)
target_compile_features(glint_test_runner PRIVATE cxx_std_20)  # it links no glint target to carry it
target_compile_definitions(glint_test_runner PUBLIC CATCH_CONFIG_DISABLE_EXCEPTIONS)
set(GLINT_TEST_RUNNER_OPTIONS -O0 -fno-exceptions)
if(GLINT_SANITIZE)
  list(APPEND GLINT_TEST_RUNNER_OPTIONS -fno-sanitize=all)
endif()
target_compile_options(glint_test_runner PRIVATE ${GLINT_TEST_RUNNER_OPTIONS})

# The tests' own code in the sanitizer build (the test binaries and check programs, not the library, glint::io
# or the tools, which keep the preset's -O1): -O0, where ASan checks every access as written and the
# instrumentation costs half the compile time (test_toksvig_mips.cpp took 17 s at -O1 and 9 s at -O0
# here), and no libFuzzer coverage, which only the code the fuzz targets reach needs. The support files
# that walk every texel or cell of a result (reading chains back, comparing them, summing fields) keep
# -O1 (and parse their headers themselves: the precompiled one is -O0): at -O0 each vector index is a
# call, and they took the real-map chain test from 10 s to 16 s.
set(GLINT_TEST_CODE_OPTIONS "")
if(GLINT_SANITIZE)
  list(APPEND GLINT_TEST_CODE_OPTIONS -O0)
  set_source_files_properties(toksvig_test_support.cpp wave_test_support.cpp PROPERTIES COMPILE_OPTIONS -O1
                              SKIP_PRECOMPILE_HEADERS ON)
endif()
if(GLINT_BUILD_FUZZERS)
  list(APPEND GLINT_TEST_CODE_OPTIONS -fno-sanitize=fuzzer-no-link)
endif()

# The core tests, built as engines build the core: no exceptions, no RTTI, VK_NO_PROTOTYPES.
add_executable(glint-tests
  gpu.cpp
  self_test_kernel.cpp
  test_context.cpp
  test_grid_mesh.cpp
  test_specular_lut.cpp
  test_volk_host.cpp
  test_wave_oracles.cpp
  test_wave_sim.cpp
  test_wave_blocking.cpp
  test_wave_sim_errors.cpp
  test_wave_surface.cpp
  wave_test_support.cpp
  test_toksvig_mips.cpp
  toksvig_test_support.cpp
  ${GLINT_VOLK_SOURCE_DIR}/volk.c
  resource_ledger.cpp
  test_resource_accounting.cpp
  test_failure_paths.cpp
  test_threads.cpp
  test_wave_soak.cpp
)
target_link_libraries(glint-tests PRIVATE glint_test_runner glint::glint glint_shaders ${CMAKE_DL_LIBS})
# Every test file parses the whole of catch.hpp, about 2.6 s a file here: each test binary parses it once.
target_precompile_headers(glint-tests PRIVATE "$<$<COMPILE_LANGUAGE:CXX>:<catch2/catch.hpp$<ANGLE-R>>")
target_include_directories(glint-tests PRIVATE ${PROJECT_SOURCE_DIR}/lib ${PROJECT_SOURCE_DIR}/shaders)
target_compile_definitions(glint-tests PRIVATE VK_NO_PROTOTYPES GLINT_EXAMPLE_DATA_DIR="${PROJECT_SOURCE_DIR}/examples/data")
target_compile_options(glint-tests PRIVATE $<$<COMPILE_LANGUAGE:CXX>:-fno-exceptions -fno-rtti -Wall -Wextra -Wno-missing-field-initializers>)
target_compile_options(glint-tests PRIVATE ${GLINT_TEST_CODE_OPTIONS})
catch_discover_tests(glint-tests PROPERTIES ENVIRONMENT "${GLINT_TEST_ENVIRONMENT}" LABELS core)

if(TARGET glint::io)
  # glint::io and the tools parse files and arguments with libraries that use exceptions (Catch2 itself
  # runs without them here too: the shared runner).
  add_executable(glint-io-tests
    gpu.cpp
    test_io.cpp
    test_wave_tool.cpp
    resource_ledger.cpp
  )
  # Normal-map files and the Toksvig chain on the real maps; the tests write odd files with OpenImageIO.
  target_sources(glint-io-tests PRIVATE test_normal_map_files.cpp test_toksvig_real_maps.cpp toksvig_test_support.cpp)
  target_link_libraries(glint-io-tests PRIVATE PkgConfig::OpenImageIO)
  target_link_libraries(glint-io-tests PRIVATE glint_test_runner glint::glint glint::io)
  target_compile_options(glint-io-tests PRIVATE ${GLINT_TEST_CODE_OPTIONS})
  target_precompile_headers(glint-io-tests PRIVATE "$<$<COMPILE_LANGUAGE:CXX>:<catch2/catch.hpp$<ANGLE-R>>")
  target_include_directories(glint-io-tests PRIVATE ${PROJECT_SOURCE_DIR}/lib ${PROJECT_SOURCE_DIR}/shaders)
  target_compile_definitions(glint-io-tests PRIVATE GLINT_EXAMPLE_DATA_DIR="${PROJECT_SOURCE_DIR}/examples/data"
                                                    GLINT_TEST_OUTPUT_DIR="${CMAKE_CURRENT_BINARY_DIR}/output")
  file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/output)
  catch_discover_tests(glint-io-tests PROPERTIES ENVIRONMENT "${GLINT_TEST_ENVIRONMENT}" LABELS io)

  # glint-wave run from outside: hidden cases of glint-io-tests drive the tool and check its output.
  if(TARGET glint-wave)
    foreach(check IN ITEMS reference errors)
      add_test(NAME tools.wave.${check} COMMAND glint-io-tests "[wave-tool-${check}]")
      set_tests_properties(tools.wave.${check} PROPERTIES LABELS tools
        ENVIRONMENT "${GLINT_TEST_ENVIRONMENT};GLINT_WAVE_TOOL=$<TARGET_FILE:glint-wave>")
    endforeach()
  endif()
endif()

# A consumer project links glint, once through the installed package and once with add_subdirectory.
set(GLINT_CONSUMER_DIR ${CMAKE_CURRENT_BINARY_DIR}/consumer)
set(GLINT_CONSUMER_SANITIZER_SOURCES "")
if(GLINT_SANITIZE)
  set(GLINT_CONSUMER_SANITIZER_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/sanitizers/keep_libraries_loaded.cpp)
endif()
# Into an empty prefix: what an earlier install left there (another build's glint::io, say) must not count.
add_test(NAME install.package
  COMMAND sh -c "'${CMAKE_COMMAND}' -E rm -rf '${GLINT_CONSUMER_DIR}/prefix' && '${CMAKE_COMMAND}' --install '${PROJECT_BINARY_DIR}' --prefix '${GLINT_CONSUMER_DIR}/prefix'")
set_tests_properties(install.package PROPERTIES FIXTURES_SETUP glint_installed LABELS consumer)
# The installed package's glint::io is found with OpenImageIO and asked for by COMPONENTS io; without
# OpenImageIO (pkg-config finding nothing) the core alone is found, builds and runs, and asking for io
# fails with the reason. As a subproject glint builds no glint::io unless asked (GLINT_BUILD_IO), so the
# add_subdirectory consumer runs without OpenImageIO too.
function(glint_add_consumer_test name)
  add_test(NAME consumer.${name}
    COMMAND ${CMAKE_COMMAND}
      -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/consumer -DBINARY_DIR=${GLINT_CONSUMER_DIR}/${name}
      -DPREFIX=${GLINT_CONSUMER_DIR}/prefix -DMODE=find_package -DGENERATOR=${CMAKE_GENERATOR}
      -DSANITIZER_SOURCES=${GLINT_CONSUMER_SANITIZER_SOURCES} ${ARGN} -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run.cmake)
  set_tests_properties(consumer.${name} PROPERTIES FIXTURES_REQUIRED glint_installed LABELS consumer
                       ENVIRONMENT "${GLINT_TEST_ENVIRONMENT}" FAIL_REGULAR_EXPRESSION "validation (error|warning)")
  set(GLINT_CONSUMER_TESTS ${GLINT_CONSUMER_TESTS} consumer.${name} PARENT_SCOPE)
endfunction()
set(GLINT_CONSUMER_TESTS consumer.add_subdirectory)
if(TARGET glint::io)
  glint_add_consumer_test(find_package -DCOMPONENTS=io -DEXPECT_IO=ON)
  # The README's plain find_package defines glint::io too where OpenImageIO is there (configure only).
  glint_add_consumer_test(find_package_plain -DEXPECT_IO=ON -DSTEPS=configure)
  glint_add_consumer_test(find_package_io_without_openimageio -DCOMPONENTS=io -DHIDE_OPENIMAGEIO=ON
                          "-DCONFIGURE_ERROR=component io: glint::io needs OpenImageIO")
else()
  glint_add_consumer_test(find_package -DEXPECT_IO=OFF)
endif()
glint_add_consumer_test(find_package_without_openimageio -DHIDE_OPENIMAGEIO=ON -DEXPECT_IO=OFF)
add_test(NAME consumer.add_subdirectory
  COMMAND ${CMAKE_COMMAND}
    -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/consumer -DBINARY_DIR=${GLINT_CONSUMER_DIR}/add_subdirectory
    -DGLINT_SOURCE_DIR=${PROJECT_SOURCE_DIR} -DMODE=add_subdirectory -DGENERATOR=${CMAKE_GENERATOR}
    -DSPIRV_CACHE_DIR=${GLINT_SPIRV_CACHE_DIR} -DHIDE_OPENIMAGEIO=ON -DEXPECT_IO=OFF
    -DSANITIZER_SOURCES=${GLINT_CONSUMER_SANITIZER_SOURCES} -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run.cmake)
set_tests_properties(consumer.add_subdirectory PROPERTIES LABELS consumer ENVIRONMENT "${GLINT_TEST_ENVIRONMENT}"
                     FAIL_REGULAR_EXPRESSION "validation (error|warning)")

# The water demo, checked the way a person would look at it (label `water`).
if(TARGET glint-water)
  add_executable(water-check water_check.cpp)
  target_link_libraries(water-check PRIVATE pond glint::io)
  add_test(NAME water.frames_and_wake
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/water/water_frames_test.sh $<TARGET_FILE:glint-water>
            $<TARGET_FILE:water-check> ${CMAKE_CURRENT_BINARY_DIR}/output/water)
  set_tests_properties(water.frames_and_wake PROPERTIES LABELS water ENVIRONMENT "${GLINT_TEST_ENVIRONMENT}")
  if(TARGET glint-water-viewer)
    find_program(GLINT_XVFB Xvfb REQUIRED)
    find_program(GLINT_XWD xwd REQUIRED)
    add_test(NAME water.viewer_window
      COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/water/viewer_test.sh $<TARGET_FILE:glint-water-viewer>
              $<TARGET_FILE:water-check> ${CMAKE_CURRENT_BINARY_DIR}/output/viewer)
    set_tests_properties(water.viewer_window PROPERTIES LABELS water ENVIRONMENT "${GLINT_TEST_ENVIRONMENT}")
    # The held frame needs its marker, and must be one the run draws: refused before a window opens.
    add_test(NAME tools.viewer.refuses_screenshot_without_marker
      COMMAND ${CMAKE_COMMAND} "-DEXPECT=--screenshot-frame requires --marker"
              -P ${CMAKE_CURRENT_SOURCE_DIR}/run_expect_error.cmake -- $<TARGET_FILE:glint-water-viewer> --screenshot-frame 5)
    add_test(NAME tools.viewer.refuses_screenshot_after_last_frame
      COMMAND ${CMAKE_COMMAND} "-DEXPECT=--screenshot-frame 50: after the last of --frames 41"
              -P ${CMAKE_CURRENT_SOURCE_DIR}/run_expect_error.cmake -- $<TARGET_FILE:glint-water-viewer> --frames 41
              --screenshot-frame 50 --marker ${CMAKE_CURRENT_BINARY_DIR}/output/viewer-never-written)
    set_tests_properties(tools.viewer.refuses_screenshot_without_marker tools.viewer.refuses_screenshot_after_last_frame
                         PROPERTIES LABELS tools ENVIRONMENT "${GLINT_TEST_ENVIRONMENT}")
  endif()
endif()

# glint-bake lut: writes a table, which a checker holds to the CPU reference; bad input is refused.
if(TARGET glint-bake)
  add_executable(check_lut_file check_lut_file.cpp)
  target_link_libraries(check_lut_file PRIVATE glint::glint glint::io)
  target_compile_options(check_lut_file PRIVATE ${GLINT_TEST_CODE_OPTIONS})
  set(GLINT_LUT_OUT ${CMAKE_CURRENT_BINARY_DIR}/output/tools)
  file(MAKE_DIRECTORY ${GLINT_LUT_OUT})
  function(glint_lut_bakes layout format exponents)
    set(name tools.bake_lut.${layout}_${format})
    set(file ${GLINT_LUT_OUT}/lut_${layout}_${format}.exr)
    add_test(NAME ${name}
      COMMAND ${CMAKE_COMMAND} -DFILES=${file} -P ${CMAKE_CURRENT_SOURCE_DIR}/run_expect_files.cmake
              -- $<TARGET_FILE:glint-bake> lut --exponent ${exponents} --size 48 --format ${format} --layout ${layout}
                 --validate --out ${file})
    set_tests_properties(${name} PROPERTIES LABELS tools ENVIRONMENT "${GLINT_TEST_ENVIRONMENT}"
                         FIXTURES_SETUP ${name} FAIL_REGULAR_EXPRESSION "validation (error|warning)")
    add_test(NAME ${name}.check COMMAND check_lut_file ${file} ${layout} ${format} 48 ${exponents})
    set_tests_properties(${name}.check PROPERTIES LABELS tools FIXTURES_REQUIRED ${name})
  endfunction()
  glint_lut_bakes(warped r16f 1,40,512)
  glint_lut_bakes(seed r32f 8,64)
  # glint_lut_refuses(<name> <stderr regex> <arguments after "glint-bake lut">...)
  function(glint_lut_refuses name expect)
    add_test(NAME tools.bake_lut.refuses_${name}
      COMMAND ${CMAKE_COMMAND} -DEXPECT=${expect} -P ${CMAKE_CURRENT_SOURCE_DIR}/run_expect_error.cmake
              -- $<TARGET_FILE:glint-bake> lut ${ARGN})
    set_tests_properties(tools.bake_lut.refuses_${name} PROPERTIES LABELS tools ENVIRONMENT "${GLINT_TEST_ENVIRONMENT}")
  endfunction()
  set(never ${GLINT_LUT_OUT}/never.exr)
  glint_lut_refuses(zero_exponent "--exponent 0: must be finite and > 0" --exponent 8,0 --out ${never})
  glint_lut_refuses(negative_exponent "--exponent -2: must be finite and > 0" --exponent -2 --out ${never})
  glint_lut_refuses(nan_exponent "--exponent nan: must be finite and > 0" --exponent nan --out ${never})
  glint_lut_refuses(text_exponent "--exponent 'abc': not a number" --exponent abc --out ${never})
  glint_lut_refuses(size_1 "--size 1: must be at least 2" --exponent 8 --size 1 --out ${never})
  glint_lut_refuses(size_over_limit "--size 1000000: must be 2[.][.][0-9]+" --exponent 8 --size 1000000 --out ${never})
  glint_lut_refuses(format "--format rgba8: must be r16f or r32f" --exponent 8 --format rgba8 --out ${never})
  glint_lut_refuses(layout "--layout spiral: must be seed or warped" --exponent 8 --layout spiral --out ${never})
  glint_lut_refuses(no_out "--out is required" --exponent 8)
endif()

# glint-bake mips on the real maps: the GPU bake (with validation) and the CPU reference bake of the
# same map agree level by level; bad input is refused with one line. Outputs go to the build tree.
if(TARGET glint-bake)
  add_executable(check_mips_files check_mips_files.cpp)
  target_link_libraries(check_mips_files PRIVATE glint::glint glint::io)
  target_compile_options(check_mips_files PRIVATE ${GLINT_TEST_CODE_OPTIONS})
  set(GLINT_MIPS_OUT ${CMAKE_CURRENT_BINARY_DIR}/output/tools)
  set(GLINT_NORMALS ${PROJECT_SOURCE_DIR}/examples/data/normals)
  file(MAKE_DIRECTORY ${GLINT_MIPS_OUT})
  # glint_mips_bakes(<name> <map> <arguments>...): GPU and CPU bakes of <map>, then their comparison,
  # and each file's level 0 against the map decoded by check_mips_files itself (with the --green,
  # --no-renormalize and --exponent among <arguments>).
  function(glint_mips_bakes name map)
    set(test tools.bake_mips.${name})
    set(green opengl)
    if(";${ARGN};" MATCHES ";--green;directx;")
      set(green directx)
    endif()
    set(renormalize on)
    if(";${ARGN};" MATCHES ";--no-renormalize;")
      set(renormalize off)
    endif()
    set(exponent 0)
    if(";${ARGN};" MATCHES ";--exponent;([^;]+);")
      set(exponent ${CMAKE_MATCH_1})
    endif()
    foreach(where gpu cpu)
      set(cpu_flag)
      if(where STREQUAL "cpu")
        set(cpu_flag --cpu)
      endif()
      set(files "${GLINT_MIPS_OUT}/${name}_${where}.exr;${GLINT_MIPS_OUT}/${name}_${where}_alpha.exr")
      add_test(NAME ${test}.${where}
        COMMAND ${CMAKE_COMMAND} "-DFILES=${files}" -P ${CMAKE_CURRENT_SOURCE_DIR}/run_expect_files.cmake
                -- $<TARGET_FILE:glint-bake> mips ${GLINT_NORMALS}/${map} --out ${GLINT_MIPS_OUT}/${name}_${where}.exr
                   --roughness ${GLINT_MIPS_OUT}/${name}_${where}_alpha.exr ${ARGN} ${cpu_flag})
      set_tests_properties(${test}.${where} PROPERTIES LABELS tools ENVIRONMENT "${GLINT_TEST_ENVIRONMENT}"
                           FIXTURES_SETUP ${test}.${where} FAIL_REGULAR_EXPRESSION "validation (error|warning)")
    endforeach()
    add_test(NAME ${test}.gpu_matches_cpu
      COMMAND ${CMAKE_COMMAND} -E chdir ${GLINT_MIPS_OUT} sh -c
              "$<TARGET_FILE:check_mips_files> ${name}_gpu.exr ${name}_cpu.exr ${GLINT_NORMALS}/${map} ${green} ${renormalize} ${exponent} && $<TARGET_FILE:check_mips_files> ${name}_gpu_alpha.exr ${name}_cpu_alpha.exr")
    set_tests_properties(${test}.gpu_matches_cpu PROPERTIES LABELS tools
                         FIXTURES_REQUIRED "${test}.gpu;${test}.cpu")
  endfunction()
  glint_mips_bakes(stucco pmndrs_normals_0001.png --exponent 64 --base-alpha 0.3 --validate)
  glint_mips_bakes(waves_per_level pmndrs_normals_0007.png --path per-level --green directx --no-renormalize
                   --exponent 16 --roughness-map ${GLINT_NORMALS}/pmndrs_normals_0007.png --roughness-channel 2 --validate)
  # --time: GPU timestamps around two records of the chain (bake_timestamps.cpp), with validation on.
  add_test(NAME tools.bake_mips.time
    COMMAND ${CMAKE_COMMAND} "-DEXPECT=median of 2 runs: GPU [0-9]+[.][0-9]+ ms" -P ${CMAKE_CURRENT_SOURCE_DIR}/run_expect_output.cmake
            -- $<TARGET_FILE:glint-bake> mips ${GLINT_NORMALS}/pmndrs_normals_0001.png --out ${GLINT_MIPS_OUT}/time.exr
               --time 2 --validate)
  set_tests_properties(tools.bake_mips.time PROPERTIES LABELS tools ENVIRONMENT "${GLINT_TEST_ENVIRONMENT}"
                       FAIL_REGULAR_EXPRESSION "validation (error|warning)")
  add_test(NAME tools.bake_mips.help
    COMMAND ${CMAKE_COMMAND} -DEXPECT=--roughness-map -P ${CMAKE_CURRENT_SOURCE_DIR}/run_expect_output.cmake
            -- $<TARGET_FILE:glint-bake> mips --help)
  set_tests_properties(tools.bake_mips.help PROPERTIES LABELS tools)
  # glint_mips_refuses(<name> <stderr regex> <arguments after "glint-bake mips">...)
  function(glint_mips_refuses name expect)
    add_test(NAME tools.bake_mips.refuses_${name}
      COMMAND ${CMAKE_COMMAND} -DEXPECT=${expect} -P ${CMAKE_CURRENT_SOURCE_DIR}/run_expect_error.cmake
              -- $<TARGET_FILE:glint-bake> mips ${ARGN})
    set_tests_properties(tools.bake_mips.refuses_${name} PROPERTIES LABELS tools ENVIRONMENT "${GLINT_TEST_ENVIRONMENT}")
  endfunction()
  set(never ${GLINT_MIPS_OUT}/never.exr)
  set(map ${GLINT_NORMALS}/pmndrs_normals_0001.png)
  glint_mips_refuses(missing_input "no_such_map.png': no such file" ${GLINT_MIPS_OUT}/no_such_map.png --out ${never})
  glint_mips_refuses(not_an_image "README.md': not an image" ${GLINT_NORMALS}/README.md --out ${never})
  glint_mips_refuses(encoding_name "--encoding: rgb9 not in" ${map} --out ${never} --encoding rgb9)
  glint_mips_refuses(unsuited_encoding "cannot be read as rg16Unorm" ${map} --out ${never} --encoding rg16)
  glint_mips_refuses(roughness_without_base "--roughness needs one of" ${map} --out ${never} --roughness ${never})
  glint_mips_refuses(base_without_roughness "need --roughness" ${map} --out ${never} --base-alpha 0.5)
  glint_mips_refuses(roughness_map_size "is 501 x 512, the normal map is 512 x 512" ${map} --out ${never}
                     --roughness ${never} --roughness-map ${GLINT_NORMALS}/pmndrs_normals_0007.png)
  glint_mips_refuses(exponent_range "--exponent: Value -3 not in range" ${map} --out ${never} --exponent -3)
  glint_mips_refuses(no_out "--out is required" ${map})
endif()

# glint-toksvig-compare: glint's GPU path (fp16 chain, R16F LUT) keeps the float64 Toksvig gain over the
# renormalized mips but 2 percentage points at every level and exponent, on a synthetic map and a real one
# (small sizes); it also renders a tiny before/after image with validation on; bad input is refused.
if(TARGET glint-toksvig-compare)
  set(GLINT_COMPARE_OUT ${CMAKE_CURRENT_BINARY_DIR}/output/tools)
  file(MAKE_DIRECTORY ${GLINT_COMPARE_OUT})
  add_test(NAME tools.toksvig_compare.synthetic
    COMMAND glint-toksvig-compare --synthetic 128 --max-gain-loss 0.02 --min-gain 0.6 --validate
            --json ${GLINT_COMPARE_OUT}/toksvig_compare_synthetic.json --png ${GLINT_COMPARE_OUT}/toksvig_compare_synthetic.png
            --panel-width 64 --panel-height 48 --gt-side 4)
  add_test(NAME tools.toksvig_compare.real_map
    COMMAND glint-toksvig-compare --map ${PROJECT_SOURCE_DIR}/examples/data/normals/pmndrs_normals_0001.png --crop 128
            --max-gain-loss 0.02 --min-gain 0.6 --validate --json ${GLINT_COMPARE_OUT}/toksvig_compare_0001.json)
  set_tests_properties(tools.toksvig_compare.synthetic tools.toksvig_compare.real_map PROPERTIES LABELS tools
                       ENVIRONMENT "${GLINT_TEST_ENVIRONMENT}" FAIL_REGULAR_EXPRESSION "validation (error|warning)")
  add_test(NAME tools.toksvig_compare.refuses_exponent
    COMMAND ${CMAKE_COMMAND} "-DEXPECT=--image-exponent 7: must be 16, 40 or 128" -P ${CMAKE_CURRENT_SOURCE_DIR}/run_expect_error.cmake
            -- $<TARGET_FILE:glint-toksvig-compare> --image-exponent 7)
  add_test(NAME tools.toksvig_compare.refuses_missing_map
    COMMAND ${CMAKE_COMMAND} -DEXPECT=no_such_map -P ${CMAKE_CURRENT_SOURCE_DIR}/run_expect_error.cmake
            -- $<TARGET_FILE:glint-toksvig-compare> --map ${GLINT_COMPARE_OUT}/no_such_map.png)
  # Sizes past the parser's bounds (a 20000-pixel image, 2 x 10^10 doubles) are refused before any work.
  add_test(NAME tools.toksvig_compare.refuses_panel_width
    COMMAND ${CMAKE_COMMAND} "-DEXPECT=--panel-width, --panel-height must be <= 4096"
            -P ${CMAKE_CURRENT_SOURCE_DIR}/run_expect_error.cmake -- $<TARGET_FILE:glint-toksvig-compare> --panel-width 5000)
  add_test(NAME tools.toksvig_compare.refuses_synthetic_size
    COMMAND ${CMAKE_COMMAND} "-DEXPECT=--synthetic must be <= 4096"
            -P ${CMAKE_CURRENT_SOURCE_DIR}/run_expect_error.cmake -- $<TARGET_FILE:glint-toksvig-compare> --synthetic 100000)
  set_tests_properties(tools.toksvig_compare.refuses_exponent tools.toksvig_compare.refuses_missing_map
                       tools.toksvig_compare.refuses_panel_width tools.toksvig_compare.refuses_synthetic_size PROPERTIES
                       LABELS tools ENVIRONMENT "${GLINT_TEST_ENVIRONMENT}")
endif()

# glint-bench runs (--quick) and writes JSON with every key it promises (label `bench`; no timing checks).
if(TARGET glint-bench)
  add_test(NAME bench.quick_json
    COMMAND ${CMAKE_COMMAND} -DBENCH=$<TARGET_FILE:glint-bench> -DOUT=${CMAKE_CURRENT_BINARY_DIR}/output/bench/bench.json
            -P ${CMAKE_CURRENT_SOURCE_DIR}/bench_smoke.cmake)
  file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/output/bench)
  set_tests_properties(bench.quick_json PROPERTIES LABELS bench ENVIRONMENT "${GLINT_TEST_ENVIRONMENT}"
                       FAIL_REGULAR_EXPRESSION "validation (error|warning)")
  # --only startup --cold-shader-cache: the start-up figures with Mesa's shader cache off, written as JSON.
  add_test(NAME bench.refuses_blocked_kernel
    COMMAND ${CMAKE_COMMAND} "-DEXPECT=--blocked-kernel: foo not in" -P ${CMAKE_CURRENT_SOURCE_DIR}/run_expect_error.cmake
            -- $<TARGET_FILE:glint-bench> --blocked-kernel foo)
  add_test(NAME bench.refuses_strip_rows
    COMMAND ${CMAKE_COMMAND} "-DEXPECT=--strip-rows: 100 not in" -P ${CMAKE_CURRENT_SOURCE_DIR}/run_expect_error.cmake
            -- $<TARGET_FILE:glint-bench> --strip-rows 100)
  set_tests_properties(bench.refuses_blocked_kernel bench.refuses_strip_rows PROPERTIES LABELS bench)
  add_test(NAME bench.startup_cold_json
    COMMAND ${CMAKE_COMMAND} -DBENCH=$<TARGET_FILE:glint-bench> -DOUT=${CMAKE_CURRENT_BINARY_DIR}/output/bench/startup.json
            -DMODE=startup_cold -P ${CMAKE_CURRENT_SOURCE_DIR}/bench_smoke.cmake)
  set_tests_properties(bench.startup_cold_json PROPERTIES LABELS bench ENVIRONMENT "${GLINT_TEST_ENVIRONMENT}"
                       FAIL_REGULAR_EXPRESSION "validation (error|warning)")
endif()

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
  set_property(TEST ${GLINT_CONSUMER_TESTS} APPEND PROPERTY ENVIRONMENT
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
  add_test(NAME tool.glint-info
    COMMAND ${CMAKE_COMMAND} "-DEXPECT=glint needs: Vulkan 1[.]3" -P ${CMAKE_CURRENT_SOURCE_DIR}/run_expect_output.cmake
            -- $<TARGET_FILE:glint-info> --validate)
  set_tests_properties(tool.glint-info PROPERTIES LABELS tools
                       FAIL_REGULAR_EXPRESSION "validation (error|warning)"
                       ENVIRONMENT "${GLINT_TEST_ENVIRONMENT};${GLINT_SANITIZER_ENVIRONMENT}")
  # Refused with its own one-line message (not any non-zero exit: a sanitizer report exits 1 too).
  add_test(NAME tool.glint-info.bad-argument
    COMMAND ${CMAKE_COMMAND} "-DEXPECT=^glint-info: .*not expected: --no-such-option"
            -P ${CMAKE_CURRENT_SOURCE_DIR}/run_expect_error.cmake -- $<TARGET_FILE:glint-info> --no-such-option)
  set_tests_properties(tool.glint-info.bad-argument PROPERTIES LABELS tools
                       ENVIRONMENT "${GLINT_TEST_ENVIRONMENT};${GLINT_SANITIZER_ENVIRONMENT}")
endif()

# Soak tests: label soak, left out of the quick suite (test preset default) and run by `ctest --preset
# soak` (CI: .ci/reliability). A Catch test tagged [.soak] is hidden from discovery and registered here:
#   add_test(NAME soak.<what> COMMAND glint-tests "[soak]")
#   set_tests_properties(soak.<what> PROPERTIES LABELS soak ENVIRONMENT "${GLINT_TEST_ENVIRONMENT}")
add_test(NAME soak.wave_sim_million_steps COMMAND glint-tests "[soak]")
set_tests_properties(soak.wave_sim_million_steps PROPERTIES LABELS soak TIMEOUT 1800
                     ENVIRONMENT "${GLINT_TEST_ENVIRONMENT};${GLINT_SANITIZER_ENVIRONMENT}")

# The sanitizer build runs every test above with the sanitizers' options and suppressions, the tools'
# included; tools that load the validation layer keep it loaded to exit, as the test binaries do, so
# that the layer's own leaks are recognised by their module (lsan.supp).
if(GLINT_SANITIZE)
  foreach(tool IN ITEMS glint-info glint-bake glint-wave glint-water glint-water-viewer glint-toksvig-compare glint-bench
                        water-check check_lut_file check_mips_files)
    if(TARGET ${tool})
      glint_sanitizer_support(${tool})
    endif()
  endforeach()
  get_property(glint_directory_tests DIRECTORY PROPERTY TESTS)
  foreach(test IN LISTS glint_directory_tests)
    set_property(TEST ${test} APPEND PROPERTY ENVIRONMENT ${GLINT_SANITIZER_ENVIRONMENT})
  endforeach()
endif()
