// glint-fuzz-make-seeds <corpus directory>: writes the seed corpora of the fuzz targets, small real
// inputs each target's format describes: image files written by glint::io (and one cut short), argument
// lists for each tool, and grid sizes around the documented limits. Run it again after changing an input
// format; the files are kept in tests/fuzz/corpus/<target>/.
#include <glint/io.h>

#include <cstdint>
#include <cstdio>
#include <cstring>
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

// The image fuzzer's input: a selector byte (extension index in fuzz_image_files.cpp's kExtensions; bit
// 7 for readSubimages, bit 6 for readNormalMap), then the file.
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

// Fields of a description, as fuzz_descriptions.cpp takes them (FuzzInput: little-endian, floats as bits).
struct Fields {
  std::string bytes;
  Fields& byte(uint8_t value) {
    bytes.push_back(char(value));
    return *this;
  }
  Fields& u32(uint32_t value) {
    for (int i = 0; i < 4; ++i) bytes.push_back(char((value >> (8 * i)) & 0xff));
    return *this;
  }
  Fields& f32(float value) {
    uint32_t bits;
    std::memcpy(&bits, &value, 4);
    return u32(bits);
  }
  // layout, "force SHADER_READ_ONLY", stages, access
  Fields& state(uint32_t layout, uint32_t stages, uint32_t access) { return u32(layout).byte(0).u32(stages).u32(access); }
};

// A WaveSimDesc: size, k, cell size, speed, damping, step rate, steps per frame, raise, 4 edges, sponge
// width and strength, drops, bodies, blend (choice byte, pick), published state, frames in flight.
std::string waveSim(uint32_t width, uint32_t height, float courant, float speed, uint8_t edge, uint8_t blendPick) {
  Fields f;
  f.byte(0).u32(width).u32(height).f32(courant).f32(0.05f).f32(speed).f32(0.1f).f32(60.0f).u32(8).byte(0);
  for (int i = 0; i < 4; ++i) f.byte(edge);
  f.u32(16).f32(0.2f).u32(64).u32(4).byte(0).byte(blendPick).state(5, 0x88, 0x20).u32(2);
  return f.bytes;
}

// A SpecularLutDesc: exponents (count, values), size, format (choice byte, pick), layout, final state.
std::string specularLut(std::vector<float> exponents, uint32_t width, uint32_t height, uint8_t formatPick,
                        uint8_t layout) {
  Fields f;
  f.byte(1).byte(uint8_t(exponents.size()));
  for (float s : exponents) f.f32(s);
  f.u32(width).u32(height).byte(0).byte(formatPick).byte(layout).state(5, 0x80, 0x20);
  return f.bytes;
}

// A ToksvigMipGeneratorDesc: size, encoding, green, renormalize, exponent, roughness, base alpha, unit,
// path, block side (raw, then "mod 20").
std::string toksvig(uint32_t width, uint32_t height, uint8_t encoding, float exponent, uint8_t roughness, uint8_t path) {
  Fields f;
  f.byte(2).u32(width).u32(height).byte(encoding).byte(0).byte(1).f32(exponent).byte(roughness).f32(0.4f).byte(0);
  f.byte(path).u32(0).byte(0);
  return f.bytes;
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
  // The same files read as normal maps (selector bit 6), into the Toksvig CPU reference chain.
  for (const char* name : {"rgb_3x2", "rgba_2x2", "truncated_8x8", "rgb_2x3", "rgb_8x8"}) {
    std::string bytes = readFile(corpus / "image_files" / name);
    bytes[0] = char(bytes[0] | 0x40);
    writeFile(corpus / "image_files" / (std::string("normal_map_") + name), bytes);
  }

  const uint8_t glintInfo = 0;  // index in fuzz_tool_arguments.cpp's kTools
  writeFile(corpus / "tool_arguments" / "info_none", arguments(glintInfo, {}));
  writeFile(corpus / "tool_arguments" / "info_device", arguments(glintInfo, {"--device", "llvmpipe"}));
  writeFile(corpus / "tool_arguments" / "info_device_equals", arguments(glintInfo, {"--device=0", "--validate"}));
  writeFile(corpus / "tool_arguments" / "info_help", arguments(glintInfo, {"--help"}));
  writeFile(corpus / "tool_arguments" / "info_unknown", arguments(glintInfo, {"--frobnicate", "3"}));
  writeFile(corpus / "tool_arguments" / "info_missing_value", arguments(glintInfo, {"--device"}));

  const uint8_t wave = 1, water = 2, bench = 3, compare = 4;
  writeFile(corpus / "tool_arguments" / "wave_run",
            arguments(wave, {"--init", "in.exr", "--steps", "100", "--k", "0.3", "--out", "out.exr", "--boundary", "sponge"}));
  writeFile(corpus / "tool_arguments" / "wave_k_zero",
            arguments(wave, {"--init", "in.exr", "--steps", "1", "--k", "0", "--out", "o.exr"}));
  writeFile(corpus / "tool_arguments" / "wave_help", arguments(wave, {"--help"}));
  writeFile(corpus / "tool_arguments" / "water_run",
            arguments(water, {"--width", "64", "--height", "48", "--frames", "3", "--no-rain"}));
  writeFile(corpus / "tool_arguments" / "water_out_of_range", arguments(water, {"--grid", "5"}));
  writeFile(corpus / "tool_arguments" / "bench_quick", arguments(bench, {"--quick", "--runs", "2", "--json", "b.json"}));
  writeFile(corpus / "tool_arguments" / "bench_bad_runs", arguments(bench, {"--runs", "0"}));
  writeFile(corpus / "tool_arguments" / "compare_synthetic",
            arguments(compare, {"--synthetic", "128", "--image-exponent", "40", "--panel-width", "64"}));
  writeFile(corpus / "tool_arguments" / "compare_bad_exponent", arguments(compare, {"--image-exponent", "7"}));
  const uint8_t bake = 5, viewer = 6;
  writeFile(corpus / "tool_arguments" / "bake_mips_run",
            arguments(bake, {"mips", "n.png", "--out", "m.exr", "--exponent", "64", "--roughness", "r.exr", "--base-alpha",
                             "0.3"}));
  writeFile(corpus / "tool_arguments" / "bake_mips_help", arguments(bake, {"mips", "--help"}));
  writeFile(corpus / "tool_arguments" / "bake_lut_run",
            arguments(bake, {"lut", "--exponent", "1,40,512", "--size", "48", "--layout", "seed", "--out", "l.exr"}));
  writeFile(corpus / "tool_arguments" / "bake_lut_bad_exponent", arguments(bake, {"lut", "--exponent", "8,abc", "--out", "l.exr"}));
  writeFile(corpus / "tool_arguments" / "bake_no_subcommand", arguments(bake, {}));
  writeFile(corpus / "tool_arguments" / "viewer_run",
            arguments(viewer, {"--width", "640", "--height", "360", "--frames", "90", "--screenshot-frame", "40"}));

  writeFile(corpus / "grid_mesh" / "seed_128", gridSize(128, 128));
  writeFile(corpus / "grid_mesh" / "smallest", gridSize(2, 2));
  writeFile(corpus / "grid_mesh" / "largest_columns", gridSize(4096, 2));
  writeFile(corpus / "grid_mesh" / "too_few_columns", gridSize(1, 5));
  writeFile(corpus / "grid_mesh" / "too_many_rows", gridSize(3, 4097));

  writeFile(corpus / "descriptions" / "wave_default", waveSim(128, 128, 0.0f, 1.0f, 0, 0));
  writeFile(corpus / "descriptions" / "wave_absorbing_blend", waveSim(40, 24, 0.0f, 1.0f, 3, 1));
  writeFile(corpus / "descriptions" / "wave_sponge_rgba_blend", waveSim(64, 32, 0.0f, 1.0f, 4, 2));
  writeFile(corpus / "descriptions" / "wave_k_over_bound", waveSim(16, 16, 0.0f, 100.0f, 0, 0));
  writeFile(corpus / "descriptions" / "wave_k_direct", waveSim(16, 9, 0.25f, 0.0f, 2, 0));
  writeFile(corpus / "descriptions" / "wave_too_wide", waveSim(16385, 2, 0.0f, 1.0f, 0, 0));
  writeFile(corpus / "descriptions" / "lut_warped", specularLut({8.0f, 64.0f, 512.0f}, 32, 32, 0, 1));
  writeFile(corpus / "descriptions" / "lut_seed_r32f", specularLut({16.0f}, 8, 4, 1, 0));
  writeFile(corpus / "descriptions" / "lut_no_exponents", specularLut({}, 8, 4, 0, 1));
  writeFile(corpus / "descriptions" / "lut_zero_exponent", specularLut({0.0f}, 8, 4, 0, 1));
  writeFile(corpus / "descriptions" / "toksvig_rgba8", toksvig(19, 12, 0, 32.0f, 1, 1));
  writeFile(corpus / "descriptions" / "toksvig_rg16_host_roughness", toksvig(8, 8, 3, 0.0f, 2, 1));
  writeFile(corpus / "descriptions" / "toksvig_zero_width", toksvig(0, 8, 0, 8.0f, 0, 1));
  writeFile(corpus / "descriptions" / "toksvig_bad_encoding", toksvig(4, 4, 7, 8.0f, 0, 1));

  fs::remove_all(scratch);
  if (!ok) return 1;
  std::printf("seeds written under %s\n", corpus.c_str());
  return 0;
}
