// ReadRgbImage and PillowLanczosResize against Pillow itself (Debian's python3-pil 9.4).
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "image/image_io.h"
#include "image/pillow_resize.h"
#include "test_support.h"

namespace depth_hints {
namespace {

namespace fs = std::filesystem;
using testing::MakeScratchDir;
using testing::RunShell;
using testing::SharedDir;
using testing::SystemPython;

// Each test removes its scratch folder when it passes and keeps it for a look when it fails.

// Runs a Python script (given as text) with Debian's python3 in dir; fails the test on error.
void RunPython(const fs::path& dir, const std::string& script) {
  const fs::path script_path = dir / "reference.py";
  std::ofstream(script_path) << script;
  std::string output;
  const int status = RunShell(
      "cd '" + dir.string() + "' && " + SystemPython() + " " + script_path.string(), &output);
  ASSERT_EQ(status, 0) << output;
}

// Every byte equal; on failure says how many differ and by how much.
void ExpectSameBytes(const cv::Mat& actual, const cv::Mat& expected, const std::string& what) {
  ASSERT_EQ(actual.size(), expected.size()) << what;
  ASSERT_EQ(actual.type(), expected.type()) << what;
  cv::Mat diff;
  cv::absdiff(actual, expected, diff);
  diff = diff.reshape(1);
  double max_diff = 0;
  cv::minMaxLoc(diff, nullptr, &max_diff);
  EXPECT_EQ(cv::countNonZero(diff), 0) << what << ": bytes differ, by up to " << max_diff;
}

std::vector<fs::path> KittiPngs() {
  std::vector<fs::path> paths;
  for (const auto& entry : fs::recursive_directory_iterator(SharedDir() / "data" / "kitti_raw")) {
    if (entry.is_regular_file() && entry.path().extension() == ".png") {
      paths.push_back(entry.path());
    }
  }
  std::sort(paths.begin(), paths.end());
  return paths;
}

TEST(PillowReferenceTest, KittiPngAndJpegDecodeAndResizeToTrainingSize) {
  DEPTH_HINTS_REQUIRE_SHARED();
  const std::vector<fs::path> inputs = KittiPngs();
  ASSERT_FALSE(inputs.empty());
  const fs::path dir = MakeScratchDir("pillow_kitti");
  {
    std::ofstream list(dir / "inputs.txt");
    for (const auto& path : inputs) list << path.string() << "\n";
  }
  // For image i: i_png.png (the PNG resized), and for each JPEG copy, i_jpg.jpg (Pillow's, quality
  // 92) and i_monodepth2.jpg (ImageMagick's, made with monodepth2's conversion command),
  // <copy>_decoded.png and <copy>.png (the JPEG as Pillow decodes it, and resized).
  ASSERT_NO_FATAL_FAILURE(RunPython(dir, R"(
import subprocess
from PIL import Image
paths = open('inputs.txt').read().split()
for i, path in enumerate(paths):
    im = Image.open(path).convert('RGB')
    im.resize((1024, 320), Image.LANCZOS).save(f'{i}_png.png', compress_level=1)
    im.save(f'{i}_jpg.jpg', quality=92)
    subprocess.run(['/usr/bin/convert', path, '-quality', '92', '-sampling-factor',
                    '2x2,1x1,1x1', f'{i}_monodepth2.jpg'], check=True)
    for copy in (f'{i}_jpg', f'{i}_monodepth2'):
        jpg = Image.open(copy + '.jpg').convert('RGB')
        jpg.save(copy + '_decoded.png', compress_level=1)
        jpg.resize((1024, 320), Image.LANCZOS).save(copy + '.png', compress_level=1)
)"));

  const cv::Size training_size(1024, 320);
  for (size_t i = 0; i < inputs.size(); ++i) {
    const std::string name = inputs[i].string();
    const fs::path prefix = dir / std::to_string(i);
    const cv::Mat png = ReadRgbImage(name);
    EXPECT_EQ(png.size(), cv::Size(1242, 375)) << name;
    ExpectSameBytes(PillowLanczosResize(png, training_size),
                    ReadRgbImage(prefix.string() + "_png.png"), name + " resized");

    for (const std::string copy : {"_jpg", "_monodepth2"}) {
      const std::string jpeg = prefix.string() + copy;
      const cv::Mat jpg = ReadRgbImage(jpeg + ".jpg");
      ExpectSameBytes(jpg, ReadRgbImage(jpeg + "_decoded.png"), jpeg + ".jpg decoded");
      ExpectSameBytes(PillowLanczosResize(jpg, training_size), ReadRgbImage(jpeg + ".png"),
                      jpeg + ".jpg resized");
    }
  }
  std::cout << "compared " << inputs.size()
            << " KITTI images as PNG and as JPEG (Pillow's and monodepth2's conversion)\n";
  if (!HasFailure()) fs::remove_all(dir);
}

struct ResizeCase {
  cv::Size in;
  cv::Size out;
  bool binary;  // only 0 and 255, which makes the most overshoot to clip
};

TEST(PillowReferenceTest, ResizeRandomImagesOfManySizes) {
  const std::vector<ResizeCase> cases = {
      {{1, 1}, {7, 3}, false},
      {{37, 5}, {8, 11}, false},
      {{3, 2}, {1, 1}, true},
      {{513, 7}, {1, 1}, false},
      {{1, 513}, {5, 2}, false},
      {{100, 60}, {333, 217}, false},
      {{100, 60}, {333, 217}, true},
      {{200, 50}, {77, 50}, false},
      {{64, 200}, {64, 33}, true},
      {{64, 20}, {64, 71}, false},
      {{20, 64}, {71, 64}, false},
      {{641, 481}, {317, 239}, false},
      {{97, 101}, {1000, 13}, true},
      {{1242, 375}, {1024, 320}, true},
      {{1242, 375}, {10, 3}, false},
      {{1242, 375}, {1242, 374}, false},
      {{1242, 375}, {2048, 640}, false},
      {{31, 17}, {31, 17}, false},
      {{2, 2}, {1000, 1}, true},
  };
  const fs::path dir = MakeScratchDir("pillow_sizes");
  cv::RNG rng(20240611);
  std::vector<cv::Mat> inputs;
  std::string py_cases;
  for (size_t i = 0; i < cases.size(); ++i) {
    const ResizeCase& c = cases[i];
    cv::Mat image(c.in, CV_8UC3);
    rng.fill(image, cv::RNG::UNIFORM, 0, c.binary ? 2 : 256);
    if (c.binary) image *= 255;
    WriteRgbPng((dir / (std::to_string(i) + "_in.png")).string(), image);
    inputs.push_back(image);
    py_cases += "(" + std::to_string(c.out.width) + ", " + std::to_string(c.out.height) + "), ";
  }
  ASSERT_NO_FATAL_FAILURE(RunPython(dir, "from PIL import Image\nsizes = [" + py_cases + R"(]
for i, size in enumerate(sizes):
    im = Image.open(f'{i}_in.png').convert('RGB')
    im.resize(size, Image.LANCZOS).save(f'{i}_out.png')
)"));
  for (size_t i = 0; i < cases.size(); ++i) {
    const ResizeCase& c = cases[i];
    const std::string what = std::to_string(c.in.width) + "x" + std::to_string(c.in.height) +
                             " -> " + std::to_string(c.out.width) + "x" +
                             std::to_string(c.out.height) + (c.binary ? " (0/255)" : "");
    ExpectSameBytes(PillowLanczosResize(inputs[i], c.out),
                    ReadRgbImage((dir / (std::to_string(i) + "_out.png")).string()), what);
  }
  if (!HasFailure()) fs::remove_all(dir);
}

TEST(PillowReferenceTest, DecodeLikePillowConvertRgb) {
  const fs::path dir = MakeScratchDir("pillow_decode");
  cv::Mat image(cv::Size(67, 45), CV_8UC3);
  cv::RNG(7).fill(image, cv::RNG::UNIFORM, 0, 256);
  WriteRgbPng((dir / "rgb.png").string(), image);
  // Each variant is saved by Pillow, and its .convert('RGB') saved as <name>.expected.png.
  ASSERT_NO_FATAL_FAILURE(RunPython(dir, R"(
from PIL import Image
rgb = Image.open('rgb.png')
assert rgb.mode == 'RGB'
variants = {
    'gray.png': rgb.convert('L'),
    'gray_alpha.png': rgb.convert('LA'),
    'bilevel.png': rgb.convert('1'),
    'palette.png': rgb.convert('P'),
    'rgba.png': rgb.convert('RGBA'),
    'gray.jpg': rgb.convert('L'),
    'rgb444.jpg': rgb,
    'progressive.jpg': rgb,
}
options = {'rgb444.jpg': {'subsampling': 0, 'quality': 95},
           'progressive.jpg': {'progressive': True, 'quality': 80}}
for name, im in variants.items():
    im.save(name, **options.get(name, {}))
    Image.open(name).convert('RGB').save(name + '.expected.png')
)"));
  for (const char* name : {"gray.png", "gray_alpha.png", "bilevel.png", "palette.png", "rgba.png",
                           "gray.jpg", "rgb444.jpg", "progressive.jpg"}) {
    const std::string path = (dir / name).string();
    ExpectSameBytes(ReadRgbImage(path), ReadRgbImage(path + ".expected.png"), name);
  }
  ExpectSameBytes(ReadRgbImage((dir / "rgb.png").string()), image, "rgb.png round trip");
  if (!HasFailure()) fs::remove_all(dir);
}

TEST(PillowReferenceTest, ChannelOrderIsRgbBothWays) {
  const fs::path dir = MakeScratchDir("pillow_channels");
  const cv::Mat red(3, 4, CV_8UC3, cv::Scalar(255, 0, 0));
  WriteRgbPng((dir / "red_by_us.png").string(), red);
  ASSERT_NO_FATAL_FAILURE(RunPython(dir, R"(
from PIL import Image
ours = Image.open('red_by_us.png')
assert ours.mode == 'RGB' and ours.getpixel((0, 0)) == (255, 0, 0), (ours.mode, ours.getpixel((0, 0)))
Image.new('RGB', (4, 3), (255, 0, 0)).save('red_by_pillow.png')
)"));
  ExpectSameBytes(ReadRgbImage((dir / "red_by_pillow.png").string()), red, "red by Pillow");
  if (!HasFailure()) fs::remove_all(dir);
}

TEST(PillowReferenceTest, CmykJpegIsRejected) {
  const fs::path dir = MakeScratchDir("pillow_cmyk");
  ASSERT_NO_FATAL_FAILURE(RunPython(dir, R"(
from PIL import Image
Image.new('CMYK', (8, 8), (10, 20, 30, 40)).save('cmyk.jpg')
)"));
  const std::string path = (dir / "cmyk.jpg").string();
  try {
    ReadRgbImage(path);
    FAIL() << "expected ImageError";
  } catch (const ImageError& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("CMYK"), std::string::npos) << e.what();
  }
  if (!HasFailure()) fs::remove_all(dir);
}

}  // namespace
}  // namespace depth_hints
