# Every shader glint embeds. Each becomes glint_shaders/<stem>_<stage>.spv.h.
glint_embed_shaders(
  TARGET glint_shaders
  NAMESPACE glint::spirv
  INCLUDE_DIRS ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/include
  SOURCES
    self_test.comp
    specular_lut_bake_r16f.comp
    specular_lut_bake_r32f.comp
    toksvig_functions_test.comp
)
