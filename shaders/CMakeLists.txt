# Every shader glint embeds. Each becomes glint_shaders/<stem>_<stage>.spv.h.
glint_embed_shaders(
  TARGET glint_shaders
  NAMESPACE glint::spirv
  INCLUDE_DIRS ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/include
  SOURCES
    self_test.comp
    toksvig_mips_per_level.comp
    toksvig_mips_single_pass.comp
)
