# Programs a user runs. Tools parse arguments with CLI11 and read and write files with glint::io.
find_package(CLI11 CONFIG REQUIRED)

add_executable(glint-info glint_info.cpp)
target_link_libraries(glint-info PRIVATE glint::glint CLI11::CLI11)

if(TARGET glint::io)
  add_executable(glint-wave glint_wave.cpp)
  target_link_libraries(glint-wave PRIVATE glint::glint glint::io CLI11::CLI11)
endif()
