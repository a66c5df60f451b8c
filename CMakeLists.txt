cmake_minimum_required(VERSION 3.25)
project(glint VERSION 0.1.0 DESCRIPTION "GPU wave simulation and Toksvig specular for Vulkan engines" LANGUAGES C CXX)

set(GLINT_TOP_LEVEL ${PROJECT_IS_TOP_LEVEL})
option(GLINT_BUILD_TESTS "Build glint's tests" ${GLINT_TOP_LEVEL})
option(GLINT_BUILD_EXAMPLES "Build glint's examples and command-line tools" ${GLINT_TOP_LEVEL})
option(GLINT_INSTALL "Generate glint's install rules" ${GLINT_TOP_LEVEL})
option(GLINT_BUILD_DEMOS "With GLINT_BUILD_EXAMPLES: the water demo, its viewer and glint-bench" ON)
option(GLINT_BUILD_IO "Build glint::io (OpenImageIO image files: the tools, examples and io tests need it)" ${GLINT_TOP_LEVEL})
option(GLINT_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(GLINT_BUILD_FUZZERS "Build the libFuzzer targets of tests/fuzz (clang, with GLINT_SANITIZE)" OFF)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)

# A build type of our own only as the top-level project: under add_subdirectory the engine's choice,
# even none, is glint's too.
if(GLINT_TOP_LEVEL AND NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()

if(GLINT_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

if(GLINT_BUILD_FUZZERS)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang" OR NOT GLINT_SANITIZE OR NOT GLINT_BUILD_TESTS)
    message(FATAL_ERROR "GLINT_BUILD_FUZZERS needs clang (libFuzzer), GLINT_SANITIZE and GLINT_BUILD_TESTS: use the sanitize preset")
  endif()
  # Coverage for libFuzzer in everything built here; the fuzz targets themselves link -fsanitize=fuzzer.
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

# Vulkan headers only: the library never links the loader. glslangValidator, spirv-opt and spirv-val
# compile, optimize and check the embedded shaders.
find_package(Vulkan 1.3 REQUIRED COMPONENTS glslangValidator)
find_program(GLINT_SPIRV_OPT spirv-opt REQUIRED)
find_program(GLINT_SPIRV_VAL spirv-val REQUIRED)
set(GLINT_SPIRV_CACHE_DIR "" CACHE PATH
    "Directory that keeps spirv-opt's output by the hash of its input, shared between build trees (empty: none)")
if(GLINT_SPIRV_CACHE_DIR)
  # A relative path means the same directory from every subdirectory's custom commands.
  get_filename_component(GLINT_SPIRV_CACHE_DIR "${GLINT_SPIRV_CACHE_DIR}" ABSOLUTE BASE_DIR "${CMAKE_BINARY_DIR}")
endif()
find_package(glm REQUIRED)

include(GlintShaders)
add_subdirectory(shaders)
add_subdirectory(lib)
# The GLSL includes for an engine's own shaders (#include "glint/water_surface.glsl"): the variable
# find_package(glint) sets to the installed copy, here for a project that adds glint with add_subdirectory.
if(NOT GLINT_TOP_LEVEL)
  set(glint_GLSL_INCLUDE_DIR ${CMAKE_CURRENT_SOURCE_DIR}/shaders/include PARENT_SCOPE)
endif()

if(GLINT_BUILD_IO)
  add_subdirectory(lib/io)
endif()

if(GLINT_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()

if(GLINT_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

if(GLINT_INSTALL)
  include(GlintInstall)
endif()
