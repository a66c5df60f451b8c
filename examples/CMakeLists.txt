# Programs a user runs. Tools parse arguments with CLI11 and read and write files with glint::io.
find_package(CLI11 CONFIG REQUIRED)

add_executable(glint-info glint_info.cpp)
target_link_libraries(glint-info PRIVATE glint::glint CLI11::CLI11)

# glint-bake: offline baking, one subcommand per file (bake_<name>.cpp) registered in glint_bake.cpp.
if(TARGET glint::io)
  add_executable(glint-bake glint_bake.cpp)
  target_link_libraries(glint-bake PRIVATE glint::glint glint::io CLI11::CLI11)
  target_sources(glint-bake PRIVATE bake_mips.cpp)
endif()
