#include "train/training_data.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>

#include "dataset/split_list.h"
#include "pipeline/generate_pipeline.h"
#include "store/hint_store_reader.h"
#include "synthetic/synthetic_sequence.h"
#include "test_support.h"
#include "train_fixtures.h"

namespace depth_hints {
namespace {

namespace fs = std::filesystem;

// A two-frame synthetic drive at 192x64 with its hint store (with confidence), made once for the
// suite.
class TrainingDataTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    root_ = new fs::path(testing::MakeScratchDir("training_data"));
    options_ = new TrainingDataOptions(
        testing::WriteSyntheticDrive(*root_, 2, {192, 64}, /*keep_confidence=*/true));
  }
  static void TearDownTestSuite() {
    delete root_;
    delete options_;
  }

  static TrainingDataOptions Options() { return *options_; }

  static TrainingDataOptions* options_;
  static fs::path* root_;
};
fs::path* TrainingDataTest::root_ = nullptr;
TrainingDataOptions* TrainingDataTest::options_ = nullptr;

TEST_F(TrainingDataTest, FlipMovesImagesHintAndStereoDirectionTogether) {
  TrainingDataOptions options = Options();
  options.flip = false;
  options.colour_jitter = false;
  const TrainingSet plain(options);
  ASSERT_EQ(plain.size(), 4u);
  options.flip = true;
  const TrainingSet flipping(options);
  ASSERT_TRUE(plain.has_thin_masks());
  int flipped = 0;
  for (size_t index : {0, 1}) {  // a left and a right base image
    const TrainingExample reference = plain.Load(index, 0);
    EXPECT_FLOAT_EQ(reference.baseline, plain.image(index).side == Side::kLeft ? -0.1f : 0.1f);
    EXPECT_GT((reference.hint > 0).to(torch::kFloat).mean().item<double>(), 0.5);
    ASSERT_TRUE(reference.thin.defined());
    const double thin_share = reference.thin.mean().item<double>();
    EXPECT_GT(thin_share, 0.0);
    EXPECT_LT(thin_share, 0.5);
    for (uint64_t seed = 0; seed < 8; ++seed) {
      const TrainingExample example = flipping.Load(index, seed);
      if (example.baseline == reference.baseline) {
        EXPECT_TRUE(torch::equal(example.target, reference.target));
        continue;
      }
      ++flipped;
      EXPECT_FLOAT_EQ(example.baseline, -reference.baseline);
      EXPECT_TRUE(torch::equal(example.target, reference.target.flip({2})));
      EXPECT_TRUE(torch::equal(example.source, reference.source.flip({2})));
      EXPECT_TRUE(torch::equal(example.hint, reference.hint.flip({2})));
      EXPECT_TRUE(torch::equal(example.thin, reference.thin.flip({2})));
    }
  }
  EXPECT_GT(flipped, 0);
  EXPECT_LT(flipped, 16);
}

TEST_F(TrainingDataTest, ColourJitterChangesOnlyTheNetworkInput) {
  TrainingDataOptions options = Options();
  options.flip = false;
  const TrainingSet set(options);
  int jittered = 0;
  for (uint64_t seed = 0; seed < 8; ++seed) {
    const TrainingExample example = set.Load(2, seed);
    const TrainingExample again = set.Load(2, seed);
    EXPECT_TRUE(torch::equal(example.network_input, again.network_input));  // seeded
    if (!torch::equal(example.network_input, example.target)) {
      ++jittered;
      EXPECT_GE(example.network_input.min().item<float>(), 0.f);
      EXPECT_LE(example.network_input.max().item<float>(), 1.f);
    }
  }
  EXPECT_GT(jittered, 0);
  EXPECT_LT(jittered, 8);
}

TEST_F(TrainingDataTest, LoaderGivesTheSameBatchesWhateverThePrefetch) {
  const TrainingSet set(Options());
  BatchLoader one(set, 2, 9, 1), three(set, 2, 9, 3);
  EXPECT_EQ(one.batches_per_epoch(), 2);
  one.StartEpoch(1, 0);
  three.StartEpoch(1, 1);
  TrainingBatch a, b;
  ASSERT_TRUE(one.Next(&a));
  ASSERT_TRUE(one.Next(&a));  // batch 1
  ASSERT_TRUE(three.Next(&b));
  EXPECT_TRUE(torch::equal(a.network_input, b.network_input));
  EXPECT_TRUE(torch::equal(a.stereo.hint, b.stereo.hint));
  EXPECT_TRUE(torch::equal(a.stereo.baseline, b.stereo.baseline));
  EXPECT_FALSE(one.Next(&a));
  EXPECT_FALSE(three.Next(&b));
}

TEST_F(TrainingDataTest, ThinMasksAreTheGeneratorsAtTheTrainingSize) {
  TrainingDataOptions options = Options();
  options.flip = false;
  const TrainingSet set(options);
  const ImageId& id = set.image(0);
  const cv::Mat mask = cv::imread((fs::path(options.kitti_root) / id.sequence /
                                   ThinMaskFolder(id.side) / (FrameFileStem(id.frame) + ".png"))
                                      .string(),
                                  cv::IMREAD_GRAYSCALE);
  ASSERT_EQ(mask.size(), options.size);  // stored at the training size: nothing to resize
  const torch::Tensor thin = set.Load(0, 0).thin;
  int64_t thin_pixels = 0;
  for (int y = 0; y < mask.rows; ++y) {
    for (int x = 0; x < mask.cols; ++x) {
      const bool expected = mask.at<uint8_t>(y, x) > 0;
      ASSERT_EQ(thin[0][y][x].item<float>(), expected ? 1.f : 0.f) << x << "," << y;
      thin_pixels += expected;
    }
  }
  EXPECT_GT(thin_pixels, 0);
  // A drive without the masks (a KITTI one) gives examples without them.
  const fs::path dir = testing::MakeScratchDir("no_thin_masks");
  fs::copy(options.kitti_root, dir, fs::copy_options::recursive);
  for (const Side side : {Side::kLeft, Side::kRight}) {
    fs::remove_all(dir / id.sequence / ThinMaskFolder(side));
  }
  options.kitti_root = dir.string();
  options.hint_store.clear();
  const TrainingSet kitti_like(options);
  EXPECT_FALSE(kitti_like.has_thin_masks());
  EXPECT_FALSE(kitti_like.Load(0, 0).thin.defined());
}

TEST_F(TrainingDataTest, MinHintConfidenceMakesLessConfidentHintsHoles) {
  TrainingDataOptions options = Options();
  options.flip = false;
  const TrainingSet all(options);
  const HintStoreReader store(options.hint_store);
  ASSERT_TRUE(store.HasConfidence());
  const size_t row = *store.Find(all.image(0));
  const cv::Mat confidence = store.ReadConfidence(row, options.size);
  // A threshold inside the stored range: some hints stay, some go.
  std::vector<uint8_t> values;
  for (int y = 0; y < confidence.rows; ++y) {
    for (int x = 0; x < confidence.cols; ++x) {
      if (confidence.at<uint8_t>(y, x) > 0) values.push_back(confidence.at<uint8_t>(y, x));
    }
  }
  ASSERT_FALSE(values.empty());
  std::nth_element(values.begin(), values.begin() + values.size() / 2, values.end());
  const int threshold = values[values.size() / 2];
  ASSERT_GT(threshold, 1);
  options.min_hint_confidence = threshold;
  const TrainingSet confident(options);
  const torch::Tensor hint = all.Load(0, 0).hint, kept = confident.Load(0, 0).hint;
  int64_t dropped = 0, stayed = 0;
  for (int y = 0; y < confidence.rows; ++y) {
    for (int x = 0; x < confidence.cols; ++x) {
      const float h = hint[0][y][x].item<float>(), k = kept[0][y][x].item<float>();
      const int c = confidence.at<uint8_t>(y, x);
      if (h > 0 && c >= threshold) {
        ASSERT_EQ(k, h) << x << "," << y;
        ++stayed;
      } else {
        ASSERT_EQ(k, 0.f) << x << "," << y << " confidence " << c;
        dropped += h > 0;
      }
    }
  }
  EXPECT_GT(dropped, 0);
  EXPECT_GT(stayed, 0);
  // A store without confidence cannot be thresholded: the error names the store.
  const fs::path dir = testing::MakeScratchDir("no_confidence");
  const TrainingDataOptions plain = testing::WriteSyntheticDrive(dir, 1, options.size);
  options.kitti_root = plain.kitti_root;
  options.split_path = plain.split_path;
  options.hint_store = plain.hint_store;
  try {
    TrainingSet set(options);
    FAIL() << "no error";
  } catch (const std::runtime_error& error) {
    EXPECT_NE(std::string(error.what()).find(plain.hint_store), std::string::npos) << error.what();
    EXPECT_NE(std::string(error.what()).find("confidence"), std::string::npos) << error.what();
  }
}

TEST_F(TrainingDataTest, MissingImagesAndHintsAreNamedBeforeTraining) {
  const fs::path dir = testing::MakeScratchDir("bad_split");
  const std::string split = (dir / "split.txt").string();
  const ImageId present{SyntheticSequenceName(SyntheticSequenceOptions{}), 0, Side::kLeft};
  const ImageId absent{present.sequence, 7, Side::kRight};
  WriteSplitList(split, {present, absent});
  TrainingDataOptions options = Options();
  options.split_path = split;
  try {
    TrainingSet set(options);
    FAIL() << "no error";
  } catch (const std::runtime_error& error) {
    const std::string message = error.what();
    EXPECT_NE(message.find(split), std::string::npos) << message;
    EXPECT_NE(message.find("line 2"), std::string::npos) << message;
    EXPECT_NE(message.find("0000000007"), std::string::npos) << message;
  }
  options.split_path = Options().split_path;
  options.hint_store = (dir / "missing.h5").string();
  try {
    TrainingSet set(options);
    FAIL() << "no error";
  } catch (const std::runtime_error& error) {
    EXPECT_NE(std::string(error.what()).find("missing.h5"), std::string::npos) << error.what();
  }
}

}  // namespace
}  // namespace depth_hints
