// glint-fuzz-make-seeds <corpus directory>: writes the seed corpora of the fuzz targets, small real
// inputs each target's format describes: image files written by glint::io (and one cut short), argument
// lists for each tool, and grid sizes around the documented limits. Run it again after changing an input
// format; the files are kept in tests/fuzz/corpus/<target>/.
#include <glint/io.h>

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace {

void writeFile(const fs::path& path, const std::string& bytes) {
  fs::create_directories(path.parent_path());
  std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
}

std::string readFile(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

glint::io::FloatImage gradient(uint32_t width, uint32_t height, uint32_t channels) {
  glint::io::FloatImage image{width, height, channels, {}};
  for (uint32_t y = 0; y < height; ++y)
    for (uint32_t x = 0; x < width; ++x)
      for (uint32_t c = 0; c < channels; ++c)
        image.pixels.push_back(float(x + 2 * y + c) / float(width + 2 * height + channels));
  return image;
}

// The image fuzzer's input: a selector byte (extension index in fuzz_image_files.cpp's kExtensions, top
// bit for readSubimages), then the file.
enum Extension : uint8_t { png = 0, exr = 1, tga = 2, tif = 3, jpg = 4, hdr = 5 };
const char* const kNames[] = {".png", ".exr", ".tga", ".tif", ".jpg", ".hdr"};

bool imageSeed(const fs::path& corpus, const fs::path& scratch, const std::string& name, Extension extension,
               bool subimages, const std::vector<glint::io::FloatImage>& images, size_t keepBytes = 0) {
  const fs::path file = scratch / (name + kNames[extension]);
  glint::Status status = images.size() == 1 ? glint::io::writeImage(file.string(), images[0])
                                            : glint::io::writeSubimages(file.string(), images);
  if (!status) {
    std::fprintf(stderr, "glint-fuzz-make-seeds: %s\n", status.message().c_str());
    return false;
  }
  std::string bytes = readFile(file);
  if (keepBytes > 0 && keepBytes < bytes.size()) bytes.resize(keepBytes);
  const char selector = char(extension | (subimages ? 0x80 : 0));
  writeFile(corpus / "image_files" / name, selector + bytes);
  return true;
}

std::string arguments(uint8_t tool, const std::vector<std::string>& list) {
  std::string bytes(1, char(tool));
  for (size_t i = 0; i < list.size(); ++i) bytes += (i > 0 ? std::string(1, '\0') : "") + list[i];
  return bytes;
}

std::string gridSize(uint32_t columns, uint32_t rows) {
  std::string bytes;
  for (uint32_t value : {columns, rows})
    for (int i = 0; i < 4; ++i) bytes.push_back(char((value >> (8 * i)) & 0xff));
  return bytes;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: glint-fuzz-make-seeds <corpus directory>\n");
    return 2;
  }
  const fs::path corpus(argv[1]);
  const fs::path scratch = fs::temp_directory_path() / "glint-fuzz-make-seeds";
  fs::create_directories(scratch);

  bool ok = true;
  ok &= imageSeed(corpus, scratch, "rgb_3x2", png, false, {gradient(3, 2, 3)});
  ok &= imageSeed(corpus, scratch, "rgba_2x2", png, false, {gradient(2, 2, 4)});
  ok &= imageSeed(corpus, scratch, "truncated_8x8", png, false, {gradient(8, 8, 3)}, 60);
  ok &= imageSeed(corpus, scratch, "rgba_3x2", exr, false, {gradient(3, 2, 4)});
  ok &= imageSeed(corpus, scratch, "mips_4x4", exr, true, {gradient(4, 4, 3), gradient(2, 2, 3), gradient(1, 1, 3)});
  ok &= imageSeed(corpus, scratch, "rgb_2x3", tga, false, {gradient(2, 3, 3)});
  ok &= imageSeed(corpus, scratch, "gray_2x2", tif, false, {gradient(2, 2, 1)});
  ok &= imageSeed(corpus, scratch, "rgb_8x8", jpg, false, {gradient(8, 8, 3)});
  ok &= imageSeed(corpus, scratch, "rgb_4x2", hdr, false, {gradient(4, 2, 3)});

  const uint8_t glintInfo = 0;  // index in fuzz_tool_arguments.cpp's kTools
  writeFile(corpus / "tool_arguments" / "info_none", arguments(glintInfo, {}));
  writeFile(corpus / "tool_arguments" / "info_device", arguments(glintInfo, {"--device", "llvmpipe"}));
  writeFile(corpus / "tool_arguments" / "info_device_equals", arguments(glintInfo, {"--device=0", "--validate"}));
  writeFile(corpus / "tool_arguments" / "info_help", arguments(glintInfo, {"--help"}));
  writeFile(corpus / "tool_arguments" / "info_unknown", arguments(glintInfo, {"--frobnicate", "3"}));
  writeFile(corpus / "tool_arguments" / "info_missing_value", arguments(glintInfo, {"--device"}));

  writeFile(corpus / "grid_mesh" / "seed_128", gridSize(128, 128));
  writeFile(corpus / "grid_mesh" / "smallest", gridSize(2, 2));
  writeFile(corpus / "grid_mesh" / "largest_columns", gridSize(4096, 2));
  writeFile(corpus / "grid_mesh" / "too_few_columns", gridSize(1, 5));
  writeFile(corpus / "grid_mesh" / "too_many_rows", gridSize(3, 4097));

  fs::remove_all(scratch);
  if (!ok) return 1;
  std::printf("seeds written under %s\n", corpus.c_str());
  return 0;
}
