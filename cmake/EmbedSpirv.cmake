# cmake -DINPUT=x.spv -DOUTPUT=x.spv.h -DSYMBOL=name -DNAMESPACE=ns -P EmbedSpirv.cmake
# Writes the SPIR-V words of INPUT as a uint32_t array (little-endian host words, as Vulkan wants).
file(READ ${INPUT} hex HEX)
string(LENGTH "${hex}" hex_length)
math(EXPR remainder "${hex_length} % 8")
if(hex_length EQUAL 0 OR NOT remainder EQUAL 0)
  message(FATAL_ERROR "${INPUT} is not a whole number of 32-bit words")
endif()
# Each group of 4 bytes b0 b1 b2 b3 becomes the word 0xb3b2b1b0.
string(REGEX REPLACE "(..)(..)(..)(..)" "0x\\4\\3\\2\\1u," words "${hex}")
string(REGEX REPLACE "((0x........u,){8})" "\\1\n  " words "${words}")
file(WRITE ${OUTPUT}
"// Generated from ${INPUT} by EmbedSpirv.cmake. Do not edit.\n#pragma once\n#include <cstdint>\n\nnamespace ${NAMESPACE} {\ninline constexpr uint32_t ${SYMBOL}[] = {\n  ${words}\n};\n} // namespace ${NAMESPACE}\n")
