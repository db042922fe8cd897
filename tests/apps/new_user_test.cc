// The path a new user takes: a KITTI raw tree converted to JPEG as monodepth2 does, with only some
// of the eigen_zhou frames downloaded, made into a store of the present frames.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "cli_support.h"
#include "test_support.h"

namespace depth_hints {
namespace {

namespace fs = std::filesystem;

std::string ReadText(const fs::path& path) {
  std::ifstream file(path);
  return std::string((std::istreambuf_iterator<char>(file)), {});
}

size_t LineCount(const std::string& text) {
  return static_cast<size_t>(std::count(text.begin(), text.end(), '\n'));
}

// The shared KITTI frames as JPEG (monodepth2's ImageMagick command), calibration as it is.
fs::path JpegKittiTree(const fs::path& dir) {
  const fs::path source = testing::SharedDir() / "data/kitti_raw";
  const fs::path root = dir / "kitti_raw";
  for (const auto& entry : fs::recursive_directory_iterator(source)) {
    const fs::path relative = fs::relative(entry.path(), source);
    if (entry.is_directory()) {
      fs::create_directories(root / relative);
    } else if (entry.path().extension() == ".png") {
      std::string output;
      EXPECT_EQ(testing::RunShell("/usr/bin/convert '" + entry.path().string() +
                                      "' -quality 92 -sampling-factor 2x2,1x1,1x1 '" +
                                      (root / relative).replace_extension(".jpg").string() + "'",
                                  &output),
                0)
          << output;
    } else if (entry.path().filename().string().rfind("calib_", 0) == 0) {
      fs::copy_file(entry.path(), root / relative);
    }
  }
  return root;
}

TEST(NewUser, EigenZhouOnAHalfDownloadedJpegTreeMakesAStoreOfThePresentFrames) {
  DEPTH_HINTS_REQUIRE_SHARED();
  const fs::path dir = testing::MakeScratchDir("new_user");
  const fs::path kitti = JpegKittiTree(dir);
  ASSERT_FALSE(::testing::Test::HasFailure()) << "the JPEG copies could not be made";
  const fs::path splits = testing::SharedDir() / "splits/eigen_zhou";
  const std::string all = ReadText(splits / "train_files.txt") + ReadText(splits / "val_files.txt");
  std::ofstream(dir / "all.txt") << all;
  // The lines whose two images are there, counted here from the files.
  size_t present = 0;
  std::istringstream lines(all);
  for (std::string sequence, frame, side; lines >> sequence >> frame >> side;) {
    char stem[16];
    std::snprintf(stem, sizeof(stem), "%010d.jpg", std::stoi(frame));
    present += fs::exists(kitti / sequence / "image_02/data" / stem) &&
               fs::exists(kitti / sequence / "image_03/data" / stem);
  }
  const size_t total = LineCount(all);
  ASSERT_GT(present, 10u);
  ASSERT_GT(total, 40000u);

  const std::string job = "generate --image-ext jpg --kitti-root " + kitti.string() + " --split " +
                          (dir / "all.txt").string() + " --out " +
                          (dir / "eigen_zhou.h5").string() + " --skip-missing --threads 2";
  std::string output;
  ASSERT_EQ(testing::RunDepthHints(job + " --check", &output), 0) << output;
  EXPECT_NE(output.find(fmt::format("{} of {} images present", present, present)),
            std::string::npos)
      << output;
  EXPECT_NE(output.find(fmt::format("--skip-missing leaves out {} lines", total - present)),
            std::string::npos)
      << output;

  ASSERT_EQ(testing::RunDepthHints(job + " --quiet", &output), 0) << output;
  EXPECT_NE(output.find(fmt::format("{} of {} images done, 0 failed", present, present)),
            std::string::npos)
      << output;
  const auto summary = nlohmann::json::parse(ReadText(dir / "eigen_zhou.summary.json"));
  EXPECT_EQ(summary["images_total"], present);
  EXPECT_EQ(summary["lines_skipped"], total - present);
  EXPECT_LT(summary["failures"].size(), 1u);
  // The rate is of the images made, not of the lines left out.
  EXPECT_NEAR(summary["images_per_second"].get<double>(),
              present / summary["run_seconds"].get<double>(), 1e-6);
  EXPECT_LT(summary["images_per_second"].get<double>(), 100.0);
  EXPECT_EQ(LineCount(ReadText(dir / "eigen_zhou.skipped.txt")), total - present);
  // Every row read a JPEG, and the store is whole.
  ASSERT_EQ(testing::RunDepthHints("inspect " + (dir / "eigen_zhou.h5").string(), &output), 0)
      << output;
  EXPECT_NE(output.find(fmt::format("{} .jpg", present)), std::string::npos) << output;
  ASSERT_EQ(testing::RunDepthHints("verify --quiet " + (dir / "eigen_zhou.h5").string(), &output),
            0)
      << output;
  if (!HasFailure()) fs::remove_all(dir);
}

}  // namespace
}  // namespace depth_hints
