# glint::io: OpenImageIO image files for tools, examples and tests.
# Found through pkg-config: Debian 12's OpenImageIOConfig.cmake names tools and Python modules that the
# -dev package does not install, so find_package(OpenImageIO) fails there.
find_package(PkgConfig REQUIRED)
pkg_check_modules(OpenImageIO REQUIRED IMPORTED_TARGET GLOBAL OpenImageIO)
add_library(glint_io STATIC image_files.cpp)
add_library(glint::io ALIAS glint_io)
set_target_properties(glint_io PROPERTIES POSITION_INDEPENDENT_CODE ON EXPORT_NAME io)
target_link_libraries(glint_io PUBLIC glint PRIVATE PkgConfig::OpenImageIO)
target_compile_options(glint_io PRIVATE -Wall -Wextra -Wno-missing-field-initializers)
target_sources(glint_io PRIVATE normal_map_files.cpp)
