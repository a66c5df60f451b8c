# cmake -DSOURCE_DIR= -DBINARY_DIR= -DMODE=find_package|add_subdirectory [-DPREFIX=] [-DGLINT_SOURCE_DIR=]
#       [-DSANITIZER_SOURCES=] [-DSPIRV_CACHE_DIR=] [-DCOMPONENTS=io] [-DEXPECT_IO=ON|OFF]
#       [-DHIDE_OPENIMAGEIO=ON] [-DCONFIGURE_ERROR=<regex>] [-DSTEPS=configure] -DGENERATOR= -P run.cmake
# Configures, builds and runs the consumer project; fails on the first step that fails. SANITIZER_SOURCES:
# what the sanitizer build links into every executable (tests/sanitizers/sanitizers.cmake), empty otherwise.
# COMPONENTS and EXPECT_IO: see the consumer's CMakeLists.txt. HIDE_OPENIMAGEIO: every step runs with a
# pkg-config search path that holds nothing, as on a machine without OpenImageIO. CONFIGURE_ERROR: the
# configure step must fail and print a line that matches; nothing is built then. STEPS=configure: only
# the configure step (the consumer's CMakeLists.txt checks what find_package defined).
# The consumer builds Debug: glint's assertions on (the suite's own build is RelWithDebInfo), and about a
# quarter less compile time than Release for the add_subdirectory build of the library.
file(REMOVE_RECURSE ${BINARY_DIR})
set(args -S ${SOURCE_DIR} -B ${BINARY_DIR} -G ${GENERATOR} -DGLINT_CONSUMER_MODE=${MODE} -DCMAKE_BUILD_TYPE=Debug
         "-DGLINT_CONSUMER_SANITIZER_SOURCES=${SANITIZER_SOURCES}" "-DGLINT_CONSUMER_COMPONENTS=${COMPONENTS}")
if(DEFINED EXPECT_IO)
  list(APPEND args -DGLINT_CONSUMER_EXPECT_IO=${EXPECT_IO})
endif()
set(environment)
if(HIDE_OPENIMAGEIO)
  file(MAKE_DIRECTORY ${BINARY_DIR}-empty-pkgconfig)
  set(environment ${CMAKE_COMMAND} -E env --unset=PKG_CONFIG_PATH PKG_CONFIG_LIBDIR=${BINARY_DIR}-empty-pkgconfig)
endif()
if(MODE STREQUAL "find_package")
  list(APPEND args -DCMAKE_PREFIX_PATH=${PREFIX})
else()
  # The parent build's spirv-opt cache, if it has one: the subproject compiles the same shaders.
  list(APPEND args -DGLINT_SOURCE_DIR=${GLINT_SOURCE_DIR} "-DGLINT_SPIRV_CACHE_DIR=${SPIRV_CACHE_DIR}")
endif()
# The rebuild step builds again with nothing changed, which must do nothing: an engine that adds glint
# must not recompile glint's shaders and sources (and relink itself) on every build.
set(build_command ${environment} ${CMAKE_COMMAND} --build ${BINARY_DIR} --target consumer)
set(steps configure build rebuild run)
if(DEFINED CONFIGURE_ERROR OR STEPS STREQUAL "configure")
  set(steps configure)
endif()
foreach(step IN ITEMS ${steps})
  set(output_options)
  if(step STREQUAL "configure")
    set(command ${environment} ${CMAKE_COMMAND} ${args})
    if(DEFINED CONFIGURE_ERROR)
      set(output_options ERROR_VARIABLE output ECHO_ERROR_VARIABLE)
    endif()
  elseif(step STREQUAL "build")
    set(command ${build_command})
  elseif(step STREQUAL "rebuild")
    set(command ${build_command})
    set(output_options OUTPUT_VARIABLE output ECHO_OUTPUT_VARIABLE)
    if(GENERATOR STREQUAL "Ninja")
      list(APPEND command -- -d explain)
    endif()
  else()
    set(command ${BINARY_DIR}/consumer)
  endif()
  execute_process(COMMAND ${command} RESULT_VARIABLE result ${output_options})
  if(DEFINED CONFIGURE_ERROR)
    if(result EQUAL 0)
      message(FATAL_ERROR "consumer (${MODE}): the configure step passed; it must fail with '${CONFIGURE_ERROR}'")
    elseif(NOT output MATCHES "${CONFIGURE_ERROR}")
      message(FATAL_ERROR "consumer (${MODE}): the configure step failed, but without '${CONFIGURE_ERROR}'")
    endif()
    break()
  endif()
  if(NOT result EQUAL 0)
    message(FATAL_ERROR "consumer (${MODE}): the ${step} step failed (${result})")
  endif()
  if(step STREQUAL "rebuild" AND GENERATOR STREQUAL "Ninja" AND NOT output MATCHES "no work to do")
    message(FATAL_ERROR "consumer (${MODE}): a second build with nothing changed did work (ninja's reasons above)")
  endif()
endforeach()
