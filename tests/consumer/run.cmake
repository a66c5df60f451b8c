# cmake -DSOURCE_DIR= -DBINARY_DIR= -DMODE=find_package|add_subdirectory [-DPREFIX=] [-DGLINT_SOURCE_DIR=]
#       [-DSANITIZER_SOURCES=] [-DSPIRV_CACHE_DIR=] -DGENERATOR= -P run.cmake
# Configures, builds and runs the consumer project; fails on the first step that fails. SANITIZER_SOURCES:
# what the sanitizer build links into every executable (tests/sanitizers/sanitizers.cmake), empty otherwise.
file(REMOVE_RECURSE ${BINARY_DIR})
set(args -S ${SOURCE_DIR} -B ${BINARY_DIR} -G ${GENERATOR} -DGLINT_CONSUMER_MODE=${MODE} -DCMAKE_BUILD_TYPE=Release
         "-DGLINT_CONSUMER_SANITIZER_SOURCES=${SANITIZER_SOURCES}")
if(MODE STREQUAL "find_package")
  list(APPEND args -DCMAKE_PREFIX_PATH=${PREFIX})
else()
  # The parent build's spirv-opt cache, if it has one: the subproject compiles the same shaders.
  list(APPEND args -DGLINT_SOURCE_DIR=${GLINT_SOURCE_DIR} "-DGLINT_SPIRV_CACHE_DIR=${SPIRV_CACHE_DIR}")
endif()
foreach(step IN ITEMS configure build run)
  if(step STREQUAL "configure")
    set(command ${CMAKE_COMMAND} ${args})
  elseif(step STREQUAL "build")
    set(command ${CMAKE_COMMAND} --build ${BINARY_DIR} --target consumer)
  else()
    set(command ${BINARY_DIR}/consumer)
  endif()
  execute_process(COMMAND ${command} RESULT_VARIABLE result)
  if(NOT result EQUAL 0)
    message(FATAL_ERROR "consumer (${MODE}): the ${step} step failed (${result})")
  endif()
endforeach()
