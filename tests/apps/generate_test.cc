// The generate command end to end: bad input, option checks, JPEG input.
#include <gtest/gtest.h>

#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <tuple>
#include <vector>

#include "cli_support.h"
#include "store/hint_store_reader.h"
#include "store/store_attributes.h"
#include "store_equality.h"
#include "test_support.h"

namespace depth_hints {
namespace {

namespace fs = std::filesystem;

using testing::kSmallJob;

fs::path SampleTree(const std::string& name, int frames) {
  const fs::path root = testing::MakeScratchDir(name);
  EXPECT_TRUE(testing::MakeSampleTree(root, frames));
  return root;
}

fs::path Image(const fs::path& root, int frame, const char* camera) {
  char stem[16];
  std::snprintf(stem, sizeof(stem), "%010d", frame);
  return root / "2000_01_01/2000_01_01_drive_0001_sync" / camera / "data" /
         (std::string(stem) + ".png");
}

std::string ReadFile(const fs::path& path) {
  std::ifstream file(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(file)), {});
}

TEST(Generate, NamesEveryBadInputOnceAndDoesTheRest) {
  const fs::path root = SampleTree("generate_bad", 5);
  fs::remove(Image(root, 1, "image_02"));                                     // missing
  std::ofstream(Image(root, 2, "image_03"), std::ios::trunc) << "not a png";  // corrupt
  const std::string png = ReadFile(Image(root, 3, "image_02"));
  std::ofstream(Image(root, 3, "image_02"), std::ios::trunc | std::ios::binary)
      << png.substr(0, png.size() / 2);  // truncated
  cv::Mat small = cv::imread(Image(root, 4, "image_03").string());
  cv::resize(small, small, cv::Size(300, 100));
  cv::imwrite(Image(root, 4, "image_03").string(), small);  // size mismatch
  std::ofstream(root / "split.txt", std::ios::app)
      << "this line is malformed\n2000_01_01/2000_01_01_drive_0001_sync 0 l\n";

  const fs::path store = root / "out" / "hints.h5";
  fs::create_directories(store.parent_path());
  std::string output;
  const int status = testing::RunDepthHints("generate --kitti-root " + root.string() + " --split " +
                                                (root / "split.txt").string() + " --out " +
                                                store.string() + kSmallJob,
                                            &output);
  EXPECT_EQ(status, 3) << output;
  EXPECT_NE(output.find("2 of 12 images done, 10 failed"), std::string::npos) << output;
  for (const std::string& text :
       {Image(root, 1, "image_02").string(), Image(root, 2, "image_03").string(),
        Image(root, 3, "image_02").string(), std::string("truncated"),
        std::string("differ in size"), std::string("this line is malformed"),
        std::string("same image as line 1")}) {
    EXPECT_NE(output.find(text), std::string::npos) << "missing '" << text << "' in\n" << output;
  }

  const auto summary = nlohmann::json::parse(ReadFile(root / "out" / "hints.summary.json"));
  EXPECT_EQ(summary["images_done"], 2);
  EXPECT_EQ(summary["images_failed"], 10);
  EXPECT_EQ(summary["failures"].size(), 10u);

  const HintStoreReader reader(store.string());
  ASSERT_EQ(reader.size(), 12u);
  int done = 0;
  for (size_t row = 0; row < reader.size(); ++row) {
    const ImageRecord& record = reader.record(row);
    if (record.status == ImageStatus::kDone) {
      ++done;
      EXPECT_EQ(record.id.frame, 0);
      EXPECT_GT(record.coverage, 0.5f);
      EXPECT_EQ(record.source_width, 320);
    } else {
      EXPECT_EQ(record.status, ImageStatus::kFailed);
      EXPECT_FALSE(record.error.empty());
    }
  }
  EXPECT_EQ(done, 2);
  EXPECT_FALSE(fs::exists(store.string() + ".partial"));
}

TEST(Generate, ChecksOptionsBeforeReadingImages) {
  const fs::path root = SampleTree("generate_options", 1);
  const std::string inputs =
      " --quiet --kitti-root " + root.string() + " --split " + (root / "split.txt").string();
  const std::string job = inputs + kSmallJob;
  std::string output;
  EXPECT_EQ(testing::RunDepthHints("generate --out /nonexistent/folder/h.h5" + job, &output), 1);
  EXPECT_NE(output.find("/nonexistent/folder/h.h5"), std::string::npos) << output;

  EXPECT_EQ(testing::RunDepthHints("generate --kitti-root /nonexistent/kitti --split " +
                                       (root / "split.txt").string() + " --out " +
                                       (root / "h.h5").string(),
                                   &output),
            1);
  EXPECT_NE(output.find("/nonexistent/kitti"), std::string::npos) << output;

  EXPECT_EQ(testing::RunDepthHints(
                "generate --out " + (root / "h.h5").string() + inputs + " --sweep 3x300", &output),
            1);
  EXPECT_NE(output.find("3x300"), std::string::npos) << output;
  EXPECT_NE(testing::RunDepthHints(
                "generate --out " + (root / "h.h5").string() + inputs + " --size 12by3", &output),
            0);
  EXPECT_NE(output.find("12by3"), std::string::npos) << output;
  EXPECT_FALSE(fs::exists(root / "h.h5"));
}

TEST(Generate, ReadsJpegCopiesOfKittiFrames) {
  DEPTH_HINTS_REQUIRE_SHARED();
  const fs::path root = testing::MakeScratchDir("generate_jpeg");
  const std::string sequence = "2011_09_26/2011_09_26_drive_0001_sync";
  for (const char* camera : {"image_02", "image_03"}) {
    const fs::path source =
        testing::SharedDir() / "data/kitti_raw" / sequence / camera / "data/0000000005.png";
    const fs::path target = root / sequence / camera / "data/0000000005.jpg";
    fs::create_directories(target.parent_path());
    ASSERT_TRUE(
        cv::imwrite(target.string(), cv::imread(source.string()), {cv::IMWRITE_JPEG_QUALITY, 92}));
  }
  std::ofstream(root / "split.txt") << sequence << " 5 l\n" << sequence << " 5 r\n";
  std::string output;
  ASSERT_EQ(testing::RunDepthHints("generate --quiet --kitti-root " + root.string() + " --split " +
                                       (root / "split.txt").string() + " --out " +
                                       (root / "h.h5").string() + " --sweep 1x64,3x128",
                                   &output),
            0)
      << output;
  const HintStoreReader reader((root / "h.h5").string());
  for (size_t row = 0; row < 2; ++row) {
    EXPECT_EQ(reader.record(row).status, ImageStatus::kDone);
    EXPECT_EQ(reader.record(row).source_width, 1242);
    EXPECT_GT(reader.record(row).coverage, 0.7f);
  }
}

// The two sides of a frame are made from one decoded pair wherever the split lists them: the
// hints equal those of jobs listing one side only, and a bad file fails both sides, named once
// per row.
TEST(Generate, BothSidesOfAFrameListedApartGetTheHintsOfOneSidedJobs) {
  const fs::path root = SampleTree("generate_sides_apart", 4);
  fs::remove(Image(root, 3, "image_03"));
  const std::string sequence = "2000_01_01/2000_01_01_drive_0001_sync ";
  const std::vector<std::string> mixed = {"0 l", "1 l", "3 r", "2 r", "0 r", "3 l", "1 r"};
  const auto write_split = [&](const fs::path& path, const std::vector<std::string>& lines) {
    std::ofstream split(path);
    for (const std::string& line : lines) split << sequence << line << "\n";
  };
  write_split(root / "mixed.txt", mixed);
  std::vector<std::string> one_side[2];
  for (const std::string& line : mixed) one_side[line.back() == 'r'].push_back(line);
  write_split(root / "left.txt", one_side[0]);
  write_split(root / "right.txt", one_side[1]);
  for (const char* name : {"mixed", "left", "right"}) {
    std::string output;
    EXPECT_EQ(testing::RunDepthHints("generate --kitti-root " + root.string() + " --split " +
                                         (root / name).string() + ".txt --out " +
                                         (root / name).string() + ".h5" + kSmallJob,
                                     &output),
              3)
        << output;
  }
  const HintStoreReader store((root / "mixed.h5").string());
  const HintStoreReader left((root / "left.h5").string()), right((root / "right.h5").string());
  ASSERT_EQ(store.size(), mixed.size());
  size_t next[2] = {0, 0};
  for (size_t row = 0; row < store.size(); ++row) {
    const ImageRecord& record = store.record(row);
    const bool is_right = record.id.side == Side::kRight;
    const HintStoreReader& alone = is_right ? right : left;
    const size_t alone_row = next[is_right]++;
    SCOPED_TRACE(mixed[row]);
    ASSERT_TRUE(alone.record(alone_row).id == record.id);
    ASSERT_EQ(record.status, alone.record(alone_row).status);
    if (record.id.frame == 3) {
      EXPECT_EQ(record.status, ImageStatus::kFailed);
      EXPECT_NE(record.error.find(Image(root, 3, "image_03").stem().string()), std::string::npos)
          << record.error;
      continue;
    }
    ASSERT_EQ(record.status, ImageStatus::kDone);
    const FusedHint hint = store.ReadHint(row), expected = alone.ReadHint(alone_row);
    EXPECT_EQ(cv::countNonZero(hint.disparity != expected.disparity), 0);
    EXPECT_EQ(cv::countNonZero(hint.setting != expected.setting), 0);
    EXPECT_EQ(record.coverage, alone.record(alone_row).coverage);
  }
}

TEST(Generate, BothMatchersMakeTheSameHintsAndTheStoreSaysWhich) {
  DEPTH_HINTS_REQUIRE_SHARED();
  const fs::path dir = testing::MakeScratchDir("generate_matchers");
  const std::string sequence = "2011_09_26/2011_09_26_drive_0001_sync";
  std::ofstream(dir / "split.txt") << sequence << " 5 l\n" << sequence << " 5 r\n";
  std::vector<std::unique_ptr<HintStoreReader>> readers;
  for (const char* matcher : {"native", "opencv"}) {
    const fs::path store = dir / (std::string(matcher) + ".h5");
    std::string output;
    ASSERT_EQ(testing::RunDepthHints("generate --quiet --kitti-root " +
                                         (testing::SharedDir() / "data/kitti_raw").string() +
                                         " --split " + (dir / "split.txt").string() + " --out " +
                                         store.string() + " --size 512x160 --matcher " + matcher,
                                     &output),
              0)
        << output;
    readers.push_back(std::make_unique<HintStoreReader>(store.string()));
    EXPECT_EQ(readers.back()->attributes().matcher, matcher);
  }
  for (size_t row = 0; row < 2; ++row) {
    const FusedHint native = readers[0]->ReadHint(row), opencv = readers[1]->ReadHint(row);
    EXPECT_EQ(cv::countNonZero(native.disparity != opencv.disparity), 0) << row;
    EXPECT_EQ(cv::countNonZero(native.setting != opencv.setting), 0) << row;
    EXPECT_GT(cv::countNonZero(native.disparity > 0), 512 * 160 / 2) << row;
  }
  std::string output;
  EXPECT_NE(
      testing::RunDepthHints("generate --kitti-root . --split " + (dir / "split.txt").string() +
                                 " --out " + (dir / "x.h5").string() + " --matcher fast",
                             &output),
      0);
  EXPECT_NE(output.find("--matcher"), std::string::npos) << output;
}

// --codec szip: the store says so, holds the hints of the default codec bit for bit (and is
// smaller); verify finds it whole, merge keeps the codec of its shards and refuses to mix codecs,
// or encodes them again with the codec asked, and export writes the same .npy files as from the
// default store.
TEST(Generate, SzipCodecStoresTheSameHintsThroughVerifyMergeAndExport) {
  const fs::path dir = testing::MakeScratchDir("generate_szip");
  ASSERT_TRUE(testing::MakeSampleTree(dir / "kitti", 3));
  const std::string inputs = "generate" + testing::SampleInputs(dir / "kitti") + testing::kSmallJob;
  std::string output;
  const std::string deflate = (dir / "deflate.h5").string(), szip = (dir / "szip.h5").string();
  ASSERT_EQ(testing::RunDepthHints(inputs + " --out " + deflate, &output), 0) << output;
  ASSERT_EQ(testing::RunDepthHints(inputs + " --codec szip --out " + szip, &output), 0) << output;
  {
    const HintStoreReader a(deflate), b(szip);
    EXPECT_EQ(a.attributes().codec, StoreCodec::kDeflate);
    EXPECT_EQ(b.attributes().codec, StoreCodec::kSzip);
    ASSERT_EQ(a.size(), b.size());
    for (size_t row = 0; row < a.size(); ++row) {
      const FusedHint x = a.ReadHint(row), y = b.ReadHint(row);
      EXPECT_EQ(cv::norm(x.disparity, y.disparity, cv::NORM_INF), 0) << row;
      EXPECT_EQ(cv::norm(x.setting, y.setting, cv::NORM_INF), 0) << row;
    }
  }
  EXPECT_LT(fs::file_size(szip), fs::file_size(deflate));
  ASSERT_EQ(testing::RunDepthHints("verify " + szip, &output), 0) << output;

  // Shards of each codec; merge keeps the shards' codec, and will not join different ones.
  for (const std::string codec : {"szip", "deflate"}) {
    for (int shard = 0; shard < 2; ++shard) {
      ASSERT_EQ(testing::RunDepthHints(inputs + " --codec " + codec + " --out " +
                                           (dir / (codec + ".h5")).string() + " --shard " +
                                           std::to_string(shard) + "/2",
                                       &output),
                0)
          << output;
    }
  }
  const std::string merged = (dir / "merged.h5").string();
  ASSERT_EQ(testing::RunDepthHints("merge --out " + merged + " " +
                                       (dir / "szip.shard-0-of-2.h5").string() + " " +
                                       (dir / "szip.shard-1-of-2.h5").string(),
                                   &output),
            0)
      << output;
  ASSERT_EQ(testing::RunDepthHints("verify " + merged, &output), 0) << output;
  {
    const HintStoreReader whole(szip), joined(merged);
    EXPECT_EQ(joined.attributes().codec, StoreCodec::kSzip);
    for (size_t row = 0; row < whole.size(); ++row) {
      EXPECT_EQ(
          cv::norm(whole.ReadHint(row).disparity, joined.ReadHint(row).disparity, cv::NORM_INF), 0)
          << row;
    }
  }
  EXPECT_EQ(testing::RunDepthHints("merge --out " + (dir / "mixed.h5").string() + " " +
                                       (dir / "szip.shard-0-of-2.h5").string() + " " +
                                       (dir / "deflate.shard-1-of-2.h5").string(),
                                   &output),
            1)
      << output;
  EXPECT_NE(output.find("codec is"), std::string::npos) << output;

  // merge --codec / --deflate-level encode every image again: the deflate shards as szip give
  // the szip store's hints, the szip shards as deflate level 9 the deflate store's.
  for (const auto& [shards, coding, whole, codec] :
       {std::tuple{"deflate", " --codec szip", szip, StoreCodec::kSzip},
        std::tuple{"szip", " --codec deflate --deflate-level 9", deflate, StoreCodec::kDeflate}}) {
    const std::string stem = (dir / shards).string();
    const std::string recoded = stem + "_recoded.h5";
    ASSERT_EQ(testing::RunDepthHints("merge --out " + recoded + coding + " " + stem +
                                         ".shard-0-of-2.h5 " + stem + ".shard-1-of-2.h5",
                                     &output),
              0)
        << output;
    EXPECT_NE(output.find("encoded again"), std::string::npos) << output;
    ASSERT_EQ(testing::RunDepthHints("verify " + recoded, &output), 0) << output;
    EXPECT_EQ(HintStoreReader(recoded).attributes().codec, codec) << recoded;
    testing::ExpectSameImages(whole, recoded);
  }
  EXPECT_EQ(
      testing::RunDepthHints("merge --out " + (dir / "bad_level.h5").string() +
                                 " --deflate-level 10 " + (dir / "szip.shard-0-of-2.h5").string(),
                             &output),
      1)
      << output;

  for (const std::string& store : {deflate, szip}) {
    ASSERT_EQ(
        testing::RunDepthHints("export --format npy " + store + " " + store + ".npy", &output), 0)
        << output;
  }
  size_t compared = 0;
  for (const auto& entry : fs::recursive_directory_iterator(deflate + ".npy")) {
    // The .npy files; the folder's marker names its store.
    if (!entry.is_regular_file() || entry.path().extension() != ".npy") continue;
    const fs::path other = fs::path(szip + ".npy") / fs::relative(entry.path(), deflate + ".npy");
    std::ifstream a(entry.path(), std::ios::binary), b(other, std::ios::binary);
    const std::string x((std::istreambuf_iterator<char>(a)), {});
    const std::string y((std::istreambuf_iterator<char>(b)), {});
    EXPECT_EQ(x, y) << other;
    ++compared;
  }
  EXPECT_EQ(compared, HintStoreReader(deflate).size());
}

}  // namespace
}  // namespace depth_hints
