// glint-wave checked from outside: CTest runs these hidden cases (tools.wave.*) with GLINT_WAVE_TOOL
// naming the tool. They write an initial height field and an obstacle mask, run the tool (with
// --validate: any validation message fails the run), and hold its output to the CPU reference; bad
// input must exit non-zero with one line on stderr.
#include <glint/io.h>
#include <glint/reference/wave.h>

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

using namespace glint;

namespace {

const std::string kOutput = std::string(GLINT_TEST_OUTPUT_DIR) + "/";
constexpr uint32_t kWidth = 40, kHeight = 30;

std::string tool() {
  const char* path = std::getenv("GLINT_WAVE_TOOL");
  return path != nullptr ? path : "";
}

struct Run {
  int exitCode = -1;
  std::string stderrText;
};

Run runTool(const std::string& arguments, const std::string& name) {
  const std::string errors = kOutput + name + ".stderr.txt";
  const std::string command = "'" + tool() + "' " + arguments + " --validate --quiet 2> '" + errors + "'";
  const int status = std::system(command.c_str());
  Run run;
  run.exitCode = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  std::ifstream in(errors);
  std::stringstream text;
  text << in.rdbuf();
  run.stderrText = text.str();
  return run;
}

std::vector<float> initialHeights() {
  std::vector<float> h(kWidth * kHeight);
  for (uint32_t y = 0; y < kHeight; ++y)
    for (uint32_t x = 0; x < kWidth; ++x) {
      const float dx = float(x) - 14.5f, dy = float(y) - 12.0f;
      h[y * kWidth + x] = 0.8f * std::exp(-(dx * dx + dy * dy) / 18.0f) + 0.05f * std::sin(0.7f * float(x * y));
    }
  return h;
}

std::vector<uint8_t> obstacleMask() {
  std::vector<uint8_t> mask(kWidth * kHeight, 0);
  for (uint32_t y = 8; y < 20; ++y)
    for (uint32_t x = 26; x < 30; ++x) mask[y * kWidth + x] = 1;
  return mask;
}

void writeInputs() {
  const std::vector<float> h = initialHeights();
  io::FloatImage init{kWidth, kHeight, 2, std::vector<float>(h.size() * 2, 7.0f)};  // channel 1 is ignored
  for (size_t i = 0; i < h.size(); ++i) init.pixels[2 * i] = h[i];
  REQUIRE(io::writeImage(kOutput + "wave_init.exr", init).ok());
  const std::vector<uint8_t> mask = obstacleMask();
  io::FloatImage png{kWidth, kHeight, 1, std::vector<float>(mask.begin(), mask.end())};
  REQUIRE(io::writeImage(kOutput + "wave_obstacles.png", png).ok());
  io::FloatImage small{10, 10, 1, std::vector<float>(100, 0.0f)};
  REQUIRE(io::writeImage(kOutput + "wave_obstacles_small.png", small).ok());
}

}  // namespace

TEST_CASE("glint-wave matches the CPU reference for every boundary mode", "[.][wave-tool-reference]") {
  REQUIRE(!tool().empty());
  writeInputs();
  const float k = 0.45f, damping = 0.1f;
  const double dt = 1.0 / 50.0;
  const uint32_t steps = 400;
  struct Case {
    const char* boundary;
    WaveBoundary mode;
    bool obstacles;
  };
  const Case cases[] = {{"reflective", WaveBoundary::reflective, false}, {"fixed", WaveBoundary::fixed, false},
                        {"periodic", WaveBoundary::periodic, true},      {"absorbing", WaveBoundary::absorbing, true},
                        {"sponge", WaveBoundary::sponge, false}};
  for (const Case& c : cases) {
    INFO("--boundary " << c.boundary);
    const std::string out = kOutput + "wave_out_" + c.boundary + ".exr";
    std::string arguments = "--init '" + kOutput + "wave_init.exr' --steps " + std::to_string(steps) + " --k 0.45 --damping 0.1 --dt 0.02 --boundary " +
                            c.boundary + " --sponge-width 6 --out '" + out + "'";
    if (c.obstacles) arguments += " --obstacles '" + kOutput + "wave_obstacles.png'";
    std::filesystem::remove(out);  // what is read below must be this run's
    const Run run = runTool(arguments, std::string("wave_") + c.boundary);
    INFO(run.stderrText);
    REQUIRE(run.exitCode == 0);
    CHECK(run.stderrText.find("validation") == std::string::npos);  // also a message as the tool exits

    Result<io::FloatImage> result = io::readImage(out);
    REQUIRE(result.ok());
    CHECK(result->width == kWidth);
    CHECK(result->height == kHeight);
    CHECK(result->channels == 1);

    reference::WaveParameters parameters;
    parameters.width = kWidth;
    parameters.height = kHeight;
    parameters.courantSquared = k;
    parameters.dampingPerStep = dampingPerStep(damping, dt);
    parameters.edges = WaveEdges::all(c.mode);
    parameters.spongeWidth = 6;
    parameters.spongeStrength = 0.2f;  // WaveSimDesc's default
    reference::WaveReference cpu(parameters);
    cpu.setState(initialHeights());
    if (c.obstacles) cpu.setObstacles(obstacleMask());
    cpu.applyDisturbances();
    cpu.step(steps);
    double worst = 0, peak = 0;
    for (size_t i = 0; i < cpu.heights().size(); ++i) {
      worst = std::max(worst, double(std::abs(result->pixels[i] - cpu.heights()[i])));
      peak = std::max(peak, double(std::abs(cpu.heights()[i])));
    }
    std::printf("glint-wave --boundary %-10s%s: max |tool - reference| = %.3g (max |h| %.3g)\n", c.boundary,
                c.obstacles ? " --obstacles" : "", worst, peak);
    CHECK(worst <= 1e-5 * 0.85);  // of the initial amplitude
    CHECK(peak > 1e-3);
  }
}

TEST_CASE("glint-wave rejects bad input with one line and a non-zero exit", "[.][wave-tool-errors]") {
  REQUIRE(!tool().empty());
  writeInputs();
  const std::string init = "--init '" + kOutput + "wave_init.exr'";
  const std::string out = " --out '" + kOutput + "wave_bad.exr'";
  struct Case {
    const char* name;
    std::string arguments;
    const char* expected;
  };
  const Case cases[] = {
      {"missing_file", "--init '" + kOutput + "no_such_file.exr' --steps 10 --k 0.3" + out, "no such file"},
      {"k_too_large", init + " --steps 10 --k 0.7" + out, "0.7"},
      {"k_zero", init + " --steps 10 --k 0" + out, "--k"},
      {"wrong_mask", init + " --steps 10 --k 0.3 --obstacles '" + kOutput + "wave_obstacles_small.png'" + out,
       "10 x 10"},
      {"bad_boundary", init + " --steps 10 --k 0.3 --boundary sideways" + out, "sideways"},
      {"missing_out", init + " --steps 10 --k 0.3", "--out"},
      {"out_not_exr", init + " --steps 10 --k 0.3 --out '" + kOutput + "wave_bad.png'", "must name an .exr file"},
  };
  std::filesystem::remove(kOutput + "wave_bad.exr");
  std::filesystem::remove(kOutput + "wave_bad.png");
  for (const Case& c : cases) {
    INFO(c.name << ": " << c.arguments);
    const Run run = runTool(c.arguments, std::string("wave_error_") + c.name);
    INFO("stderr: " << run.stderrText);
    CHECK(run.exitCode != 0);
    CHECK(run.stderrText.find(c.expected) != std::string::npos);
    CHECK(run.stderrText.rfind("glint-wave: ", 0) == 0);
    // One line: a single newline, at the end.
    CHECK(std::count(run.stderrText.begin(), run.stderrText.end(), '\n') == 1);
    CHECK(run.stderrText.back() == '\n');
    // Refused before anything ran: no output file.
    CHECK(!std::filesystem::exists(kOutput + "wave_bad.exr"));
    CHECK(!std::filesystem::exists(kOutput + "wave_bad.png"));
  }
}
