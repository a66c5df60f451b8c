# cmake -DSPIRV_OPT=<spirv-opt> -DINPUT=x.spv [-DCACHE_DIR=<dir>] -P OptimizeSpirv.cmake
# Runs `spirv-opt -O --target-env=vulkan1.3` on INPUT in place. With CACHE_DIR, the result is kept there
# under a name made from the SHA-256 of the input and of the spirv-opt version and flags, and a later run
# on the same input (another build tree, a reconfigure) copies it instead of optimizing again: the
# eight-level register strips alone take spirv-opt about a minute. An entry is written under a temporary
# name and renamed into place, so build trees that share the directory never read half an entry.
if(NOT SPIRV_OPT OR NOT INPUT)
  message(FATAL_ERROR "OptimizeSpirv.cmake needs -DSPIRV_OPT=<spirv-opt> and -DINPUT=<file.spv>")
endif()
set(flags -O --target-env=vulkan1.3)

if(NOT CACHE_DIR)
  execute_process(COMMAND ${SPIRV_OPT} ${flags} ${INPUT} -o ${INPUT} COMMAND_ERROR_IS_FATAL ANY)
  return()
endif()

# SPIRV-Tools 2023.1 prints its version on stderr.
execute_process(COMMAND ${SPIRV_OPT} --version OUTPUT_VARIABLE version ERROR_VARIABLE version COMMAND_ERROR_IS_FATAL ANY)
if(NOT version MATCHES "SPIRV-Tools")
  message(FATAL_ERROR "${SPIRV_OPT} --version printed no SPIRV-Tools version ('${version}'): cannot key the cache")
endif()
file(SHA256 ${INPUT} input_hash)
string(SHA256 tool_hash "${version};${flags}")
string(SUBSTRING ${tool_hash} 0 16 tool_hash)
set(entry ${CACHE_DIR}/${input_hash}-${tool_hash}.spv)

if(EXISTS ${entry})
  file(COPY_FILE ${entry} ${INPUT})
  return()
endif()

execute_process(COMMAND ${SPIRV_OPT} ${flags} ${INPUT} -o ${INPUT} COMMAND_ERROR_IS_FATAL ANY)
file(MAKE_DIRECTORY ${CACHE_DIR})
string(RANDOM LENGTH 12 suffix)
file(COPY_FILE ${INPUT} ${entry}.${suffix}.tmp)
file(RENAME ${entry}.${suffix}.tmp ${entry})
