# A tiny engine-side project that links glint: through the installed package (find_package) or as a
# subproject (add_subdirectory), chosen by GLINT_CONSUMER_MODE. GLINT_CONSUMER_COMPONENTS: what
# find_package asks for (io or nothing); GLINT_CONSUMER_EXPECT_IO (ON or OFF, if set): whether glint::io
# must then be defined.
cmake_minimum_required(VERSION 3.25)
project(glint_consumer LANGUAGES C CXX)

if(GLINT_CONSUMER_MODE STREQUAL "add_subdirectory")
  add_subdirectory(${GLINT_SOURCE_DIR} glint)
elseif(GLINT_CONSUMER_COMPONENTS)
  find_package(glint CONFIG REQUIRED COMPONENTS ${GLINT_CONSUMER_COMPONENTS})
else()
  find_package(glint CONFIG REQUIRED)
endif()
if(DEFINED GLINT_CONSUMER_EXPECT_IO)
  if(GLINT_CONSUMER_EXPECT_IO AND NOT TARGET glint::io)
    message(FATAL_ERROR "glint::io is not defined")
  elseif(NOT GLINT_CONSUMER_EXPECT_IO AND TARGET glint::io)
    message(FATAL_ERROR "glint::io is defined, though it was not expected here")
  endif()
endif()

add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE glint::glint)

# The engine's own shaders include glint's GLSL from ${glint_GLSL_INCLUDE_DIR}, which both ways of adding
# glint set: the consumer builds a vertex shader that samples the water surface as the README shows.
if(NOT EXISTS "${glint_GLSL_INCLUDE_DIR}/glint/water_surface.glsl")
  message(FATAL_ERROR "glint_GLSL_INCLUDE_DIR ('${glint_GLSL_INCLUDE_DIR}') holds no glint/water_surface.glsl")
endif()
find_program(CONSUMER_GLSLANG glslangValidator REQUIRED)
add_custom_command(OUTPUT water.vert.spv
  COMMAND ${CONSUMER_GLSLANG} --quiet -V --target-env vulkan1.3 -I${glint_GLSL_INCLUDE_DIR}
          -o water.vert.spv ${CMAKE_CURRENT_SOURCE_DIR}/water.vert
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/water.vert VERBATIM)
add_custom_target(consumer_shaders DEPENDS water.vert.spv)
add_dependencies(consumer consumer_shaders)
# In glint's sanitizer build: keep the validation layer loaded to exit, as glint's own executables do there
# (tests/sanitizers/keep_libraries_loaded.cpp), so that LeakSanitizer can name its module.
if(GLINT_CONSUMER_SANITIZER_SOURCES)
  target_sources(consumer PRIVATE ${GLINT_CONSUMER_SANITIZER_SOURCES})
endif()
