# Programs a user runs. Tools parse arguments with CLI11 and read and write files with glint::io.
find_package(CLI11 CONFIG REQUIRED)

# Every tool's command line (tool_cli.h): the parsers, which the tools and the argument fuzzer link. One
# translation unit (a unity build), so that the header-only CLI11 is compiled once, not once per tool.
add_library(glint_tool_options STATIC
  tool_cli.cpp
  tool_output.cpp
  glint_bake_options.cpp
  glint_bench_options.cpp
  glint_info_options.cpp
  glint_toksvig_compare_options.cpp
  glint_water_options.cpp
  glint_water_viewer_options.cpp
  glint_wave_options.cpp
)
set_target_properties(glint_tool_options PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 0)
target_link_libraries(glint_tool_options PRIVATE CLI11::CLI11)
target_include_directories(glint_tool_options PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_features(glint_tool_options PUBLIC cxx_std_20)
# -O0: a tool parses its arguments once, and CLI11's code is most of this unit's compile time: 50 s at
# -O2 -g against 18 s at -O0 -g with GCC here, 60 s against 20 s under the sanitize preset's clang.
target_compile_options(glint_tool_options PRIVATE -O0 -Wall -Wextra)
# glint-toksvig-compare's default map, public so that every user of its options sees the same default.
target_compile_definitions(glint_tool_options PUBLIC
  GLINT_DEFAULT_NORMAL_MAP="${CMAKE_CURRENT_SOURCE_DIR}/data/normals/pmndrs_normals_0001.png")

add_executable(glint-info glint_info.cpp)
target_link_libraries(glint-info PRIVATE glint::glint glint_tool_options)

# The pond water demo: glint-water (headless) and glint-water-viewer (a window). The pond library is
# the engine side of the demo: scene, simulation set-up, renderer, GPU timers.
find_package(Vulkan REQUIRED)
glint_embed_shaders(
  TARGET pond_shaders
  NAMESPACE glint::spirv
  INCLUDE_DIRS ${CMAKE_CURRENT_SOURCE_DIR}/water/shaders ${PROJECT_SOURCE_DIR}/shaders/include
  SOURCES
    water/shaders/sky.vert water/shaders/sky.frag
    water/shaders/terrain.vert water/shaders/terrain.frag
    water/shaders/caustics.vert water/shaders/caustics.frag
    water/shaders/water.vert water/shaders/water.frag
    water/shaders/boat.vert water/shaders/boat.frag
    water/shaders/water_normals.frag
)
add_library(pond STATIC
  water/frame_timer.cpp
  water/gpu_objects.cpp
  water/pond_frame.cpp
  water/pond_renderer.cpp
  water/pond_scene.cpp
  water/pond_simulation.cpp
)
target_link_libraries(pond PUBLIC glint::glint Vulkan::Vulkan PRIVATE pond_shaders)
target_include_directories(pond PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(pond PUBLIC GLM_FORCE_DEPTH_ZERO_TO_ONE)
target_compile_options(pond PRIVATE -Wall -Wextra -Wno-missing-field-initializers)

# The demos (GLINT_BUILD_DEMOS): glint-water, glint-water-viewer and glint-bench. The sanitize preset
# leaves them out; the pond library stays, since glint-toksvig-compare makes its objects with it.
if(GLINT_BUILD_DEMOS)
  if(TARGET glint::io)
    add_executable(glint-water glint_water.cpp)
    target_link_libraries(glint-water PRIVATE pond glint::io glint_tool_options)
  endif()

  # The viewer needs a window (GLFW) and Dear ImGui, whose GLFW and Vulkan backends Debian ships as
  # sources beside the library.
  find_package(glfw3 3.3 QUIET)
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(ImGui QUIET IMPORTED_TARGET imgui)
  set(GLINT_IMGUI_BACKENDS /usr/share/doc/libimgui-dev/examples/backends CACHE PATH "Dear ImGui backend sources")
  if(glfw3_FOUND AND ImGui_FOUND AND EXISTS ${GLINT_IMGUI_BACKENDS}/imgui_impl_vulkan.cpp)
    add_library(pond_imgui STATIC ${GLINT_IMGUI_BACKENDS}/imgui_impl_glfw.cpp ${GLINT_IMGUI_BACKENDS}/imgui_impl_vulkan.cpp)
    target_link_libraries(pond_imgui PUBLIC PkgConfig::ImGui glfw Vulkan::Vulkan)
    target_include_directories(pond_imgui PUBLIC /usr/include/imgui /usr/include/imgui/backends)
    add_executable(glint-water-viewer glint_water_viewer.cpp)
    target_link_libraries(glint-water-viewer PRIVATE pond pond_imgui glint_tool_options)
  else()
    message(STATUS "glint-water-viewer not built: needs GLFW and Dear ImGui (Debian: libglfw3-dev, libimgui-dev)")
  endif()

  # glint-bench: timings of every part beside a bare stencil shader and the CPU references (README
  # "Performance"). It times a full pond frame, so it links the pond library.
  glint_embed_shaders(
    TARGET bench_shaders
    NAMESPACE glint::spirv
    SOURCES bench/bench_bare_step.comp
  )
  add_executable(glint-bench glint_bench.cpp)
  target_link_libraries(glint-bench PRIVATE pond bench_shaders glint::glint glint_tool_options)
endif()

# glint-bake: offline baking, one subcommand per file (bake_<name>.cpp), dispatched by glint_bake.cpp.
# glint-wave: the simulation headless, from an EXR to an EXR.
if(TARGET glint::io)
  add_executable(glint-bake glint_bake.cpp bake_mips.cpp bake_lut.cpp bake_timestamps.cpp)
  target_link_libraries(glint-bake PRIVATE glint::glint glint::io glint_tool_options)
  add_executable(glint-wave glint_wave.cpp)
  target_link_libraries(glint-wave PRIVATE glint::glint glint::io glint_tool_options)
endif()

# glint-toksvig-compare: renormalized mips against Toksvig (float64 and glint's GPU path), against the ground truth.
if(TARGET glint::io)
  glint_embed_shaders(
    TARGET toksvig_compare_shaders
    NAMESPACE glint::spirv
    INCLUDE_DIRS ${PROJECT_SOURCE_DIR}/shaders/include
    SOURCES toksvig_compare/toksvig_compare_render.comp
  )
  add_executable(glint-toksvig-compare glint_toksvig_compare.cpp)
  # pond: its GpuObjects and image barrier, the example side's one way of making Vulkan objects.
  target_link_libraries(glint-toksvig-compare PRIVATE glint::glint glint::io glint_tool_options pond
                        toksvig_compare_shaders)
endif()
