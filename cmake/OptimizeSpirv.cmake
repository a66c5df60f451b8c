# cmake -DSPIRV_OPT=<spirv-opt> -DSPIRV_VAL=<spirv-val> -DINPUT=x.spv [-DCACHE_DIR=<dir>] -P OptimizeSpirv.cmake
# Runs spirv-opt on INPUT in place with the passes of `-O` plus three more (below), then checks the
# result with spirv-val.
# With CACHE_DIR, the checked result is kept there under a name made from the SHA-256 of the input and
# of the spirv-opt version and flags, and a later run on the same input (another build tree, a
# reconfigure) copies it instead of optimizing again: the eight-level register strips alone take
# spirv-opt about half a minute. An entry is written under a temporary name and renamed into place, so
# build trees that share the directory never read half an entry. The cache only saves time: when it cannot
# be keyed or written, the shader is optimized as without it, with a warning. Nothing prunes it; entries
# are a few hundred KB at most, and deleting the directory is always safe.
if(NOT SPIRV_OPT OR NOT SPIRV_VAL OR NOT INPUT)
  message(FATAL_ERROR "OptimizeSpirv.cmake needs -DSPIRV_OPT=<spirv-opt>, -DSPIRV_VAL=<spirv-val> and -DINPUT=<file.spv>")
endif()
# The passes are `-O`'s in SPIRV-Tools 2023.1 (Debian 12), written out, with simplify-instructions,
# eliminate-dead-branches and merge-blocks inserted after loop-unroll. The blocked step's [[unroll]]
# loops leave thousands of blocks behind tests that are constant once the loop counter is, and `-O`
# runs redundancy-elimination and ssa-rewrite over all of them before anything folds them away. Folded
# first, the eight-level strips optimize in 27 s instead of 75 s (all six blocked builds in 45 s
# instead of 127 s, one core, idle), into the same instructions: each blocked build's output has the
# same count of every opcode as under `-O`, only its ids and the order of some phi operands differ, and
# every other library shader comes out byte for byte the same. Written out, the list also does not
# change under another SPIRV-Tools' idea of `-O`.
set(flags --target-env=vulkan1.3
    --wrap-opkill --eliminate-dead-branches --merge-return --inline-entry-points-exhaustive
    --eliminate-dead-functions --eliminate-dead-code-aggressive --private-to-local
    --eliminate-local-single-block --eliminate-local-single-store --eliminate-dead-code-aggressive
    --scalar-replacement=100 --convert-local-access-chains --eliminate-local-single-block
    --eliminate-local-single-store --eliminate-dead-code-aggressive --ssa-rewrite
    --eliminate-dead-code-aggressive --ccp --eliminate-dead-code-aggressive --loop-unroll
    --simplify-instructions --eliminate-dead-branches --merge-blocks  # the three inserted passes
    --eliminate-dead-branches --redundancy-elimination --combine-access-chains --simplify-instructions
    --scalar-replacement=100 --convert-local-access-chains --eliminate-local-single-block
    --eliminate-local-single-store --eliminate-dead-code-aggressive --ssa-rewrite
    --eliminate-dead-code-aggressive --vector-dce --eliminate-dead-inserts --eliminate-dead-branches
    --simplify-instructions --if-conversion --copy-propagate-arrays --reduce-load-size
    --eliminate-dead-code-aggressive --merge-blocks --redundancy-elimination --eliminate-dead-branches
    --merge-blocks --simplify-instructions)

# The cache entry for INPUT, or none: without CACHE_DIR, or when spirv-opt names no version to key it by.
set(entry "")
if(CACHE_DIR)
  # SPIRV-Tools 2023.1 prints its version on stderr.
  execute_process(COMMAND ${SPIRV_OPT} --version OUTPUT_VARIABLE version ERROR_VARIABLE version)
  if(version MATCHES "SPIRV-Tools")
    file(SHA256 ${INPUT} input_hash)
    string(SHA256 tool_hash "${version};${flags}")
    string(SUBSTRING ${tool_hash} 0 16 tool_hash)
    set(entry ${CACHE_DIR}/${input_hash}-${tool_hash}.spv)
  else()
    message(WARNING "${SPIRV_OPT} --version printed no SPIRV-Tools version ('${version}'): ${INPUT} is optimized "
                    "without the cache in ${CACHE_DIR}")
  endif()
endif()

set(hit FALSE)
if(entry AND EXISTS ${entry})
  file(COPY_FILE ${entry} ${INPUT})
  set(hit TRUE)
else()
  execute_process(COMMAND ${SPIRV_OPT} ${flags} ${INPUT} -o ${INPUT} COMMAND_ERROR_IS_FATAL ANY)
endif()
execute_process(COMMAND ${SPIRV_VAL} --target-env vulkan1.3 ${INPUT} COMMAND_ERROR_IS_FATAL ANY)
if(NOT entry OR hit)
  return()
endif()

# Kept only once checked.
string(RANDOM LENGTH 12 suffix)
file(MAKE_DIRECTORY ${CACHE_DIR})
file(COPY_FILE ${INPUT} ${entry}.${suffix}.tmp RESULT copied)
if(copied EQUAL 0)
  file(RENAME ${entry}.${suffix}.tmp ${entry} RESULT renamed)
endif()
if(NOT copied EQUAL 0 OR NOT renamed EQUAL 0)
  file(REMOVE ${entry}.${suffix}.tmp)
  message(WARNING "could not keep ${INPUT} in the spirv-opt cache ${CACHE_DIR}: ${copied} ${renamed}")
endif()
