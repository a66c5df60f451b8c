# A tiny engine-side project that links glint: through the installed package (find_package) or as a
# subproject (add_subdirectory), chosen by GLINT_CONSUMER_MODE.
cmake_minimum_required(VERSION 3.25)
project(glint_consumer LANGUAGES C CXX)

if(GLINT_CONSUMER_MODE STREQUAL "add_subdirectory")
  add_subdirectory(${GLINT_SOURCE_DIR} glint)
else()
  find_package(glint CONFIG REQUIRED)
endif()

add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE glint::glint)
# In glint's sanitizer build: keep the validation layer loaded to exit, as glint's own executables do there
# (tests/sanitizers/keep_libraries_loaded.cpp), so that LeakSanitizer can name its module.
if(GLINT_CONSUMER_SANITIZER_SOURCES)
  target_sources(consumer PRIVATE ${GLINT_CONSUMER_SANITIZER_SOURCES})
endif()
