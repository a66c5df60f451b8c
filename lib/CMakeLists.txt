# glint::glint, the core: Vulkan headers and GLM, never the loader, never OpenImageIO.
add_library(glint STATIC
  context.cpp
  grid_mesh.cpp
  headless.cpp
  pipelines.cpp
  reference_wave.cpp
  reference_specular_lut.cpp
  resources.cpp
  specular_lut.cpp
  sync.cpp
  vulkan_functions.cpp
  wave_sim.cpp
)
target_sources(glint PRIVATE normal_map.cpp reference/toksvig_mips.cpp toksvig_mip_generator.cpp)
add_library(glint::glint ALIAS glint)
set_target_properties(glint PROPERTIES POSITION_INDEPENDENT_CODE ON EXPORT_NAME glint)
target_compile_features(glint PUBLIC cxx_std_20)
target_include_directories(glint PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(glint
  PUBLIC Vulkan::Headers glm::glm
  PRIVATE $<BUILD_INTERFACE:glint_shaders> ${CMAKE_DL_LIBS})
# VK_NO_PROTOTYPES: a global vk* call in the library cannot compile. No exceptions or RTTI: engines
# built with -fno-exceptions -fno-rtti link it as it is.
target_compile_definitions(glint PRIVATE VK_NO_PROTOTYPES GLM_FORCE_DEPTH_ZERO_TO_ONE)
target_compile_options(glint PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wno-missing-field-initializers -fno-exceptions -fno-rtti)
target_include_directories(glint PRIVATE ${PROJECT_SOURCE_DIR}/shaders)
