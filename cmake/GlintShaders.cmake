# glint_embed_shaders(TARGET <name> NAMESPACE <c++ namespace> SOURCES <glsl files...>)
#
# Compiles each GLSL file to SPIR-V for Vulkan 1.3 with glslangValidator, optimizes it with spirv-opt
# (`-O`'s passes and three more, cmake/OptimizeSpirv.cmake), checks it with spirv-val and turns it
# into a header <stem>_<stage>.spv.h holding `inline constexpr uint32_t <stem>_<stage>[]`. glslang's
# SPIR-V is unoptimized (every function call, local variable and temporary as written), and a driver
# that compiles at pipeline creation pays for it there: spirv-opt halved lavapipe's
# vkCreateComputePipelines for the Toksvig single-pass shader (examples/bench/README.md). spirv-opt does
# no unsafe floating-point rewrites; the driver may still fuse or order arithmetic differently, and
# results stay within the tests' tolerances (the pond's frames moved by at most 1 in 255).
# glslangValidator writes a depfile, so a change to any #included file rebuilds the shader.
# GLINT_SPIRV_CACHE_DIR (empty: off; the presets set build/spirv-cache) keeps spirv-opt's output by the
# hash of its input, so build trees that compile the same shaders optimize each only once
# (cmake/OptimizeSpirv.cmake).
# <name> becomes an INTERFACE target whose include directory holds the generated headers.
function(glint_embed_shaders)
  cmake_parse_arguments(ARG "" "TARGET;NAMESPACE" "SOURCES;INCLUDE_DIRS" ${ARGN})
  set(out_dir ${CMAKE_CURRENT_BINARY_DIR}/embedded/glint_shaders)
  file(MAKE_DIRECTORY ${out_dir})
  set(include_flags)
  foreach(dir IN LISTS ARG_INCLUDE_DIRS)
    list(APPEND include_flags -I${dir})
  endforeach()
  set(headers)
  foreach(src IN LISTS ARG_SOURCES)
    get_filename_component(src_abs ${src} ABSOLUTE)
    get_filename_component(stem ${src} NAME_WE)
    get_filename_component(stage ${src} LAST_EXT)
    string(SUBSTRING ${stage} 1 -1 stage)
    set(symbol ${stem}_${stage})
    set(spv ${out_dir}/${symbol}.spv)
    set(header ${out_dir}/${symbol}.spv.h)
    add_custom_command(
      OUTPUT ${spv} ${header}
      COMMAND Vulkan::glslangValidator --quiet -V --target-env vulkan1.3 ${include_flags}
              --depfile ${spv}.d -o ${spv} ${src_abs}
      COMMAND ${CMAKE_COMMAND} -DSPIRV_OPT=${GLINT_SPIRV_OPT} -DSPIRV_VAL=${GLINT_SPIRV_VAL} -DINPUT=${spv}
              -DCACHE_DIR=${GLINT_SPIRV_CACHE_DIR} -P ${PROJECT_SOURCE_DIR}/cmake/OptimizeSpirv.cmake
      COMMAND ${CMAKE_COMMAND} -DINPUT=${spv} -DOUTPUT=${header} -DSYMBOL=${symbol}
              -DNAMESPACE=${ARG_NAMESPACE} -P ${PROJECT_SOURCE_DIR}/cmake/EmbedSpirv.cmake
      DEPENDS ${src_abs} ${PROJECT_SOURCE_DIR}/cmake/OptimizeSpirv.cmake ${PROJECT_SOURCE_DIR}/cmake/EmbedSpirv.cmake
      DEPFILE ${spv}.d
      COMMENT "Compiling and embedding ${src}"
      VERBATIM)
    list(APPEND headers ${header})
  endforeach()
  add_custom_target(${ARG_TARGET}_compile DEPENDS ${headers})
  add_library(${ARG_TARGET} INTERFACE)
  target_include_directories(${ARG_TARGET} INTERFACE ${CMAKE_CURRENT_BINARY_DIR}/embedded)
  add_dependencies(${ARG_TARGET} ${ARG_TARGET}_compile)
endfunction()
