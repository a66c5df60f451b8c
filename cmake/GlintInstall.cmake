# Install rules and the package config, so that engines can find_package(glint CONFIG).
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(GLINT_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/glint)
install(TARGETS glint EXPORT glintTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
# glint::io in an export set of its own, which glintConfig.cmake loads only where OpenImageIO is found:
# an engine that links the core alone never needs OpenImageIO.
set(GLINT_PACKAGE_HAS_IO OFF)
if(TARGET glint_io)
  set(GLINT_PACKAGE_HAS_IO ON)
  install(TARGETS glint_io EXPORT glintIoTargets
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
          INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  install(EXPORT glintIoTargets NAMESPACE glint:: DESTINATION ${GLINT_CMAKE_DIR})
endif()
install(DIRECTORY ${PROJECT_SOURCE_DIR}/include/glint DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
# GLSL includes for the engine's own shaders: add ${glint_GLSL_INCLUDE_DIR} to its shader include path
# and #include "glint/<name>.glsl".
install(DIRECTORY ${PROJECT_SOURCE_DIR}/shaders/include/ DESTINATION ${CMAKE_INSTALL_DATADIR}/glint/glsl)
install(EXPORT glintTargets NAMESPACE glint:: DESTINATION ${GLINT_CMAKE_DIR})
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/glintConfig.cmake.in
                              ${PROJECT_BINARY_DIR}/glintConfig.cmake INSTALL_DESTINATION ${GLINT_CMAKE_DIR}
                              PATH_VARS CMAKE_INSTALL_DATADIR)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/glintConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/glintConfig.cmake ${PROJECT_BINARY_DIR}/glintConfigVersion.cmake
        DESTINATION ${GLINT_CMAKE_DIR})
