// plot.svg in a real browser: headless Chromium renders it, and the screenshot must show a plot.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>
#include <string>

#include "glidepath/host/sim/simulation.h"
#include "png_decode.h"

namespace glidepath::host {

std::string RenderSliderRun(SimReport* report_out = nullptr);  // output_test.cc

namespace {

namespace fs = std::filesystem;

std::string FindChromium() {
  for (const char* path : {"/usr/bin/chromium", "/usr/bin/chromium-browser", "/usr/bin/google-chrome"}) {
    if (access(path, X_OK) == 0) return path;
  }
  return "";
}

struct Shot {
  png::Image image;
  std::string error;
};

// Renders `svg` at width x height and decodes the screenshot.
Shot Screenshot(const std::string& chromium, const std::string& svg, int width, int height,
                const fs::path& dir) {
  Shot shot;
  const fs::path svg_path = dir / "plot.svg";
  const fs::path png_path = dir / "shot.png";
  const fs::path profile = dir / "profile";
  std::ofstream(svg_path) << svg;
  // `timeout` so that a browser that hangs fails the test instead of stalling the suite.
  const std::string command =
      "timeout 120 " + chromium + " --headless --no-sandbox --disable-gpu --disable-quic --no-first-run"
      " --disable-background-networking --disable-component-update --disable-sync"
      " --hide-scrollbars --user-data-dir=" + profile.string() +
      " --screenshot=" + png_path.string() + " --window-size=" + std::to_string(width) + "," +
      std::to_string(height) + " file://" + svg_path.string() + " >" + (dir / "chromium.log").string() + " 2>&1";
  const int status = std::system(command.c_str());
  if (status != 0 || !fs::exists(png_path)) {
    std::ifstream log(dir / "chromium.log");
    shot.error = "chromium failed (status " + std::to_string(status) + "): " +
                 std::string(std::istreambuf_iterator<char>(log), {}).substr(0, 2000);
    return shot;
  }
  std::ifstream in(png_path, std::ios::binary);
  const std::vector<uint8_t> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  shot.error = png::Decode(bytes, &shot.image);
  return shot;
}

struct PixelCensus {
  double non_white = 0.0;  // fraction of pixels that are not near-white
  size_t colours = 0;      // distinct colours (quantized to 4 bits per channel)
  bool blue = false;       // the setpoint colour #1f77b4 is there
  bool orange = false;     // the motor colour #ff7f0e
  bool red = false;        // the fault colour #d62728
};

PixelCensus Census(const png::Image& image) {
  PixelCensus census;
  std::set<int> colours;
  size_t non_white = 0;
  const size_t pixels = static_cast<size_t>(image.width) * image.height;
  auto near = [](const uint8_t* p, int r, int g, int b) {
    return std::abs(p[0] - r) < 24 && std::abs(p[1] - g) < 24 && std::abs(p[2] - b) < 24;
  };
  for (size_t i = 0; i < pixels; ++i) {
    const uint8_t* p = &image.rgb[i * 3];
    if (p[0] < 240 || p[1] < 240 || p[2] < 240) ++non_white;
    colours.insert((p[0] >> 4) << 8 | (p[1] >> 4) << 4 | (p[2] >> 4));
    census.blue = census.blue || near(p, 0x1f, 0x77, 0xb4);
    census.orange = census.orange || near(p, 0xff, 0x7f, 0x0e);
    census.red = census.red || near(p, 0xd6, 0x27, 0x28);
  }
  census.non_white = static_cast<double>(non_white) / pixels;
  census.colours = colours.size();
  return census;
}

// The census tells a blank screenshot from a plot (so that the check below can fail).
TEST(PlotRender, CensusOfABlankImageIsBlank) {
  png::Image blank;
  blank.width = 64;
  blank.height = 32;
  blank.rgb.assign(64 * 32 * 3, 255);
  const PixelCensus census = Census(blank);
  EXPECT_EQ(census.non_white, 0.0);
  EXPECT_EQ(census.colours, 1u);
  EXPECT_FALSE(census.blue || census.orange || census.red);
}

TEST(PlotRender, ChromiumShowsThePlot) {
  const std::string chromium = FindChromium();
  if (chromium.empty()) {
    GTEST_SKIP() << "chromium is not installed (Debian package `chromium`; ./toolchain/dev installs it)";
  }
  char pattern[] = "/tmp/glidepath_plot_XXXXXX";
  ASSERT_NE(mkdtemp(pattern), nullptr);
  const fs::path dir(pattern);

  SimReport report;
  const std::string svg = RenderSliderRun(&report);
  const Shot plot = Screenshot(chromium, svg, 1320, 1400, dir);
  ASSERT_EQ(plot.error, "");
  EXPECT_EQ(plot.image.width, 1320u);
  const PixelCensus census = Census(plot.image);
  EXPECT_GT(census.non_white, 0.03) << "the screenshot is (nearly) blank";
  EXPECT_GT(census.colours, 20u);
  EXPECT_TRUE(census.blue) << "no setpoint curve";
  EXPECT_TRUE(census.orange) << "no motor curve";
  EXPECT_TRUE(census.red) << "no fault mark";

  if (std::getenv("GLIDEPATH_KEEP_PLOT") == nullptr) fs::remove_all(dir);
}

}  // namespace
}  // namespace glidepath::host
