# Every shader glint embeds. Each becomes glint_shaders/<stem>_<stage>.spv.h.
glint_embed_shaders(
  TARGET glint_shaders
  NAMESPACE glint::spirv
  INCLUDE_DIRS ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/include
  SOURCES
    self_test.comp
    wave_step.comp
    wave_step_no_absorbing.comp
    wave_disturb.comp
    wave_disturb_blend_r16f.comp
    wave_disturb_blend_rgba16f.comp
    wave_publish.comp
    wave_step_blocked.comp
    wave_step_blocked_no_absorbing.comp
    wave_step_blocked_two_levels.comp
    wave_step_blocked_two_levels_no_absorbing.comp
    wave_step_blocked_eight_levels.comp
    wave_step_blocked_eight_levels_no_absorbing.comp
    wave_step_tiled.comp
    # Test-only: they check shaders/include/glint/water_surface.glsl in the compute and vertex stages.
    test_water_surface_probe.comp
    test_water_plane.vert
    test_water_plane.frag
    test_blend_splat.vert
    test_blend_splat.frag
    specular_lut_bake_r16f.comp
    specular_lut_bake_r32f.comp
    toksvig_functions_test.comp
    toksvig_mips_per_level.comp
    toksvig_mips_single_pass.comp
    toksvig_mips_single_pass_packed.comp
    toksvig_mips_single_pass_normals.comp
    toksvig_mips_single_pass_packed_normals.comp
    toksvig_mips_single_pass_normals_no_edges.comp
    toksvig_mips_single_pass_packed_normals_no_edges.comp
)
