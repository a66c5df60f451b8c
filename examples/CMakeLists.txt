# Programs a user runs. Tools parse arguments with CLI11 and read and write files with glint::io.
find_package(CLI11 CONFIG REQUIRED)

add_executable(glint-info glint_info.cpp)
target_link_libraries(glint-info PRIVATE glint::glint CLI11::CLI11)

# glint-bake: offline baking, one subcommand per file.
add_executable(glint-bake glint_bake.cpp bake_lut.cpp)
target_link_libraries(glint-bake PRIVATE glint::glint glint::io CLI11::CLI11)
