// Checks an editor screenshot: the PNG has the expected size, is not a
// uniform image, and the selection colour appears (or, with --absent, does
// not appear) within a radius of a pixel position.
//
// usage: ui_screenshot_check PNG WIDTH HEIGHT X Y [--absent]
// Exit 0 when every check passes; otherwise prints what failed and exits 1.

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <set>
#include <string>
#include <vector>

#include <OpenImageIO/imageio.h>

namespace {

// kSelectionColor (1.0, 0.55, 0.1) after lighting: a saturated orange.
bool IsSelectionOrange(const unsigned char* p) {
  const int r = p[0], g = p[1], b = p[2];
  return r > 170 && g > 70 && g < 190 && b < 90 && r - g > 50 && g - b > 35;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 6) {
    std::fprintf(stderr, "usage: %s PNG WIDTH HEIGHT X Y [--absent]\n", argv[0]);
    return 2;
  }
  const std::string path = argv[1];
  const int want_w = std::atoi(argv[2]), want_h = std::atoi(argv[3]);
  const float x = static_cast<float>(std::atof(argv[4])),
              y = static_cast<float>(std::atof(argv[5]));
  const bool absent = argc > 6 && std::string(argv[6]) == "--absent";

  auto in = OIIO::ImageInput::open(path);
  if (!in) {
    std::fprintf(stderr, "FAIL: cannot open '%s': %s\n", path.c_str(), OIIO::geterror().c_str());
    return 1;
  }
  const OIIO::ImageSpec& spec = in->spec();
  if (spec.width != want_w || spec.height != want_h) {
    std::fprintf(stderr, "FAIL: size %dx%d, expected %dx%d\n", spec.width, spec.height, want_w,
                 want_h);
    return 1;
  }
  const int channels = spec.nchannels;
  if (channels < 3) {
    std::fprintf(stderr, "FAIL: %d channels, expected RGB\n", channels);
    return 1;
  }
  std::vector<unsigned char> px(static_cast<size_t>(spec.width) * spec.height * channels);
  if (!in->read_image(0, 0, 0, channels, OIIO::TypeDesc::UINT8, px.data())) {
    std::fprintf(stderr, "FAIL: cannot read pixels: %s\n", in->geterror().c_str());
    return 1;
  }
  in->close();

  std::set<unsigned> colours;
  for (size_t i = 0; i < px.size(); i += channels * 7) {
    colours.insert(px[i] | (px[i + 1] << 8) | (px[i + 2] << 16));
  }
  if (colours.size() < 64) {
    std::fprintf(stderr, "FAIL: only %zu distinct colours; the image is (nearly) uniform\n",
                 colours.size());
    return 1;
  }

  constexpr int kRadius = 8;
  int orange = 0;
  for (int dy = -kRadius; dy <= kRadius; ++dy) {
    for (int dx = -kRadius; dx <= kRadius; ++dx) {
      const int cx = static_cast<int>(std::lround(x)) + dx,
                cy = static_cast<int>(std::lround(y)) + dy;
      if (cx < 0 || cy < 0 || cx >= spec.width || cy >= spec.height ||
          dx * dx + dy * dy > kRadius * kRadius)
        continue;
      if (IsSelectionOrange(&px[(static_cast<size_t>(cy) * spec.width + cx) * channels])) ++orange;
    }
  }
  std::printf("%zu colours, %d selection-coloured pixels within %d px of (%.1f, %.1f)\n",
              colours.size(), orange, kRadius, x, y);
  if (!absent && orange < 20) {
    std::fprintf(stderr,
                 "FAIL: the selection colour is missing where the selected joint projects\n");
    return 1;
  }
  if (absent && orange > 0) {
    std::fprintf(stderr, "FAIL: the selection colour appears although nothing is selected\n");
    return 1;
  }
  return 0;
}
