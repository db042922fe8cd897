// Bad input at scale: a split list of thousands of lines, most of them bad in every way there
// is; each bad one is named once, with its reason, in the store index (the summary lists the
// first of them and counts the rest), every good one is done, and the exit status says "some
// failed".
#include <gtest/gtest.h>

#include <chrono>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <set>

#include "cli_support.h"
#include "pipeline/generate_pipeline.h"
#include "store/hint_store_reader.h"
#include "test_support.h"

namespace depth_hints {
namespace {

namespace fs = std::filesystem;

const std::string kSequence = "2000_01_01/2000_01_01_drive_0001_sync";

fs::path Image(const fs::path& root, int frame, const char* camera) {
  char stem[16];
  std::snprintf(stem, sizeof(stem), "%010d", frame);
  return root / kSequence / camera / "data" / (std::string(stem) + ".png");
}

std::string Line(int frame, char side) {
  return kSequence + " " + std::to_string(frame) + " " + side;
}

TEST(BadInputAtScale, NamesEveryBadLineOnceAndDoesEveryGoodOne) {
  const fs::path root = testing::MakeScratchDir("bad_scale");
  ASSERT_TRUE(testing::MakeSampleTree(root, 4));
  std::string output;
  const std::string png = [&] {
    std::ifstream file(Image(root, 0, "image_02"), std::ios::binary);
    return std::string((std::istreambuf_iterator<char>(file)), {});
  }();
  // Frames 4.. get bad files: corrupt, truncated, of another size.
  enum Kind { kCorrupt, kTruncated, kWrongSize };
  const int kBadFilesPerKind = 30;
  std::map<int, Kind> bad_files;
  cv::Mat small = cv::imread(Image(root, 0, "image_02").string());
  cv::resize(small, small, cv::Size(300, 100));
  for (int k = 0; k < 3 * kBadFilesPerKind; ++k) {
    const int frame = 4 + k;
    const Kind kind = static_cast<Kind>(k / kBadFilesPerKind);
    bad_files[frame] = kind;
    for (const char* camera : {"image_02", "image_03"}) {
      fs::copy_file(Image(root, 0, camera), Image(root, frame, camera));
    }
    if (kind == kCorrupt) {
      std::ofstream(Image(root, frame, "image_03"), std::ios::trunc) << "not a png";
    } else if (kind == kTruncated) {
      std::ofstream(Image(root, frame, "image_03"), std::ios::trunc | std::ios::binary)
          << png.substr(0, png.size() / 3);
    } else {
      cv::imwrite(Image(root, frame, "image_03").string(), small);
    }
  }
  std::ofstream split(root / "split.txt", std::ios::app);  // the 8 good images are in it
  size_t lines = 8;
  for (const auto& [frame, kind] : bad_files) split << Line(frame, 'l') << '\n', ++lines;
  const int kMissing = 2500;
  for (int frame = 1000; frame < 1000 + kMissing; ++frame) split << Line(frame, 'l') << '\n';
  lines += kMissing;
  const int kDuplicates = 300;
  for (int k = 0; k < kDuplicates; ++k) split << Line(k % 2 ? 1000 + k : k % 4, 'l') << '\n';
  lines += kDuplicates;
  const int kMalformed = 100;
  for (int k = 0; k < kMalformed; ++k) split << kSequence << " frame" << k << " l\n";
  lines += kMalformed;
  split.close();

  const fs::path store = root / "hints.h5";
  const auto start = std::chrono::steady_clock::now();
  EXPECT_EQ(testing::RunDepthHints("generate --quiet --size 256x80 --sweep 1x32,3x32 "
                                   "--kitti-root " +
                                       root.string() + " --split " + (root / "split.txt").string() +
                                       " --out " + store.string(),
                                   &output),
            3)
      << output.substr(0, 2000);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_LT(seconds, 60.0) << "bad lines must cost next to nothing";

  std::ifstream summary_file(root / "hints.summary.json");
  const auto summary = nlohmann::json::parse(summary_file);
  EXPECT_EQ(summary["images_total"], lines);
  EXPECT_EQ(summary["images_done"], 8);
  EXPECT_EQ(summary["images_failed"], lines - 8);
  // The store's index names every failure; the summary the first kListedFailures of them.
  const HintStoreReader reader(store.string());
  ASSERT_EQ(reader.size(), lines);
  std::set<std::string> named;
  std::map<std::string, int> reasons;
  size_t done = 0;
  for (size_t row = 0; row < reader.size(); ++row) {
    const ImageRecord& record = reader.record(row);
    if (record.status == ImageStatus::kDone) {
      ++done;
      EXPECT_LT(record.id.frame, 4);
      continue;
    }
    ASSERT_EQ(record.status, ImageStatus::kFailed) << row;
    const std::string& reason = record.error;
    EXPECT_TRUE(named.insert(SplitLineText(record.id) + "|" + reason).second)
        << SplitLineText(record.id) << " named twice";
    if (reason.find("lists the same image") != std::string::npos)
      ++reasons["duplicate"];
    else if (reason.find("malformed") != std::string::npos)
      ++reasons["malformed"];
    else if (reason.find("differ in size") != std::string::npos)
      ++reasons["size"];
    else if (reason.find("truncated") != std::string::npos)
      ++reasons["truncated"];
    else if (reason.find("no image") != std::string::npos ||
             reason.find("not found") != std::string::npos ||
             reason.find("missing") != std::string::npos)
      ++reasons["missing"];
    else
      ++reasons["other: " + reason.substr(0, 80)];
  }
  EXPECT_EQ(reasons["duplicate"], kDuplicates);
  EXPECT_EQ(reasons["malformed"], kMalformed);
  EXPECT_EQ(reasons["size"], kBadFilesPerKind);
  EXPECT_EQ(reasons["truncated"], kBadFilesPerKind);
  EXPECT_EQ(reasons["missing"], kMissing);
  for (const auto& [reason, count] : reasons) {
    if (reason.rfind("other", 0) == 0) {
      EXPECT_EQ(count, kBadFilesPerKind) << reason;
    }
  }
  ASSERT_GT(lines - 8, kListedFailures);
  EXPECT_EQ(summary["failures"].size(), kListedFailures);
  EXPECT_EQ(summary["failures_not_listed"], lines - 8 - kListedFailures);
  std::set<std::string> listed;
  for (const auto& failure : summary["failures"]) {
    const std::string image = failure["image"], reason = failure["reason"];
    EXPECT_TRUE(listed.insert(image + "|" + reason).second) << image << " listed twice";
    EXPECT_EQ(named.count(image + "|" + reason), 1u) << image << ": " << reason;
  }
  EXPECT_NE(output.find("... and " + std::to_string(lines - 8 - 20) +
                        " more failures: the store's index holds all, the summary JSON the first "
                        "1000"),
            std::string::npos)
      << output.substr(0, 4000);
  EXPECT_EQ(done, 8u);
  std::cout << "[ measured ] " << lines << " lines (" << lines - 8 << " bad) in " << seconds
            << " s, peak memory " << summary["peak_memory_mib"] << " MiB\n";
}

}  // namespace
}  // namespace depth_hints
