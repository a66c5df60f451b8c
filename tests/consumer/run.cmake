# cmake -DSOURCE_DIR= -DBINARY_DIR= -DMODE=find_package|add_subdirectory [-DPREFIX=] [-DGLINT_SOURCE_DIR=]
#       [-DSANITIZER_SOURCES=] [-DSPIRV_CACHE_DIR=] -DGENERATOR= -P run.cmake
# Configures, builds and runs the consumer project; fails on the first step that fails. SANITIZER_SOURCES:
# what the sanitizer build links into every executable (tests/sanitizers/sanitizers.cmake), empty otherwise.
# The consumer builds Debug: glint's assertions on (the suite's own build is RelWithDebInfo), and about a
# quarter less compile time than Release for the add_subdirectory build of the library.
file(REMOVE_RECURSE ${BINARY_DIR})
set(args -S ${SOURCE_DIR} -B ${BINARY_DIR} -G ${GENERATOR} -DGLINT_CONSUMER_MODE=${MODE} -DCMAKE_BUILD_TYPE=Debug
         "-DGLINT_CONSUMER_SANITIZER_SOURCES=${SANITIZER_SOURCES}")
if(MODE STREQUAL "find_package")
  list(APPEND args -DCMAKE_PREFIX_PATH=${PREFIX})
else()
  # The parent build's spirv-opt cache, if it has one: the subproject compiles the same shaders.
  list(APPEND args -DGLINT_SOURCE_DIR=${GLINT_SOURCE_DIR} "-DGLINT_SPIRV_CACHE_DIR=${SPIRV_CACHE_DIR}")
endif()
# The rebuild step builds again with nothing changed, which must do nothing: an engine that adds glint
# must not recompile glint's shaders and sources (and relink itself) on every build.
set(build_command ${CMAKE_COMMAND} --build ${BINARY_DIR} --target consumer)
foreach(step IN ITEMS configure build rebuild run)
  set(output_options)
  if(step STREQUAL "configure")
    set(command ${CMAKE_COMMAND} ${args})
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
  if(NOT result EQUAL 0)
    message(FATAL_ERROR "consumer (${MODE}): the ${step} step failed (${result})")
  endif()
  if(step STREQUAL "rebuild" AND GENERATOR STREQUAL "Ninja" AND NOT output MATCHES "no work to do")
    message(FATAL_ERROR "consumer (${MODE}): a second build with nothing changed did work (ninja's reasons above)")
  endif()
endforeach()
