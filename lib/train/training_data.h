// Training examples from a KITTI raw split list: both views of a stereo pair resized to the
// training size, the hint from the store, flip and colour jitter as monodepth2 does, and a
// loader that prepares batches on background threads while the training step runs.
#pragma once

#include <torch/torch.h>

#include <cstdint>
#include <deque>
#include <future>
#include <memory>
#include <mutex>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "dataset/image_id.h"
#include "train/stereo_losses.h"

namespace depth_hints {

class HintStoreReader;

struct TrainingDataOptions {
  std::string kitti_root;
  std::string split_path;  // one line per base image; its stereo partner is the other side
  std::string hint_store;  // empty: no hints (photometric loss only)
  // Hints whose stored confidence is below this count as holes (0: all hints; > 0 needs a store
  // made with --keep-confidence).
  int min_hint_confidence = 0;
  cv::Size size{320, 96};     // training resolution (width x height)
  bool flip = true;           // random horizontal flip of the whole example, p = 0.5
  bool colour_jitter = true;  // monodepth2's jitter of the network input, p = 0.5
};

// One example, H x W float tensors: images 3 x H x W in [0, 1], hint 1 x H x W (0 = no hint).
struct TrainingExample {
  torch::Tensor network_input;   // the base view after colour jitter
  torch::Tensor target, source;  // base and other view, un-jittered
  float baseline = 0;            // stereo_T[0, 3]
  torch::Tensor hint;
  torch::Tensor thin;  // 1 x H x W, 1 on thin structures; undefined without a thin mask
};

struct TrainingBatch {
  torch::Tensor network_input;  // B x 3 x H x W
  StereoBatch stereo;
};

class TrainingSet {
 public:
  // Reads the split list and checks, before any training, that every line parses, both images
  // of every pair exist and, with a store, that it holds a finished hint for every line. Throws
  // std::runtime_error naming the file and the first problems. Where the data has the
  // synthetic generator's thin-structure masks (thin_mask_0X beside image_0X) for every line,
  // examples carry them, so that training can report the hints used on thin structures.
  explicit TrainingSet(const TrainingDataOptions& options);
  ~TrainingSet();

  size_t size() const { return images_.size(); }
  bool has_thin_masks() const { return !thin_paths_.empty(); }
  const ImageId& image(size_t index) const { return images_[index]; }
  const TrainingDataOptions& options() const { return options_; }

  // Loads example `index`; flip and jitter are drawn from `augmentation_seed` alone, so an
  // example is the same whichever thread loads it. Thread-safe (store reads are serialised:
  // libhdf5 is not thread-safe). Throws std::runtime_error naming the file on a read failure.
  TrainingExample Load(size_t index, uint64_t augmentation_seed) const;

 private:
  TrainingDataOptions options_;
  std::vector<ImageId> images_;
  std::vector<std::string> base_paths_, other_paths_, thin_paths_;
  std::vector<size_t> store_rows_;
  std::unique_ptr<HintStoreReader> store_;
  mutable std::mutex store_mutex_;
};

// Batches of an epoch in a fixed order: a permutation of the set drawn from (seed, epoch), cut
// into batches of batch_size (the last partial batch is dropped, as monodepth2 does).
// `prefetch` batches are loaded ahead on their own threads.
class BatchLoader {
 public:
  BatchLoader(const TrainingSet& set, int batch_size, uint64_t seed, int prefetch);
  ~BatchLoader();

  int64_t batches_per_epoch() const;
  // Starts `epoch` at batch `first_batch`, dropping batches still in flight.
  void StartEpoch(int epoch, int64_t first_batch);
  // The next batch of the epoch; false at its end. Adds the time spent waiting to wait_seconds.
  bool Next(TrainingBatch* batch);
  double wait_seconds() const { return wait_seconds_; }

 private:
  TrainingBatch LoadBatch(int epoch, int64_t batch) const;
  void Refill();

  const TrainingSet& set_;
  int batch_size_;
  uint64_t seed_;
  int prefetch_;
  int epoch_ = 0;
  int64_t next_to_load_ = 0;
  std::deque<std::future<TrainingBatch>> in_flight_;
  double wait_seconds_ = 0;
};

// A mixed 64-bit seed of several values (splitmix64 of each in turn).
uint64_t MixSeed(std::initializer_list<uint64_t> values);

}  // namespace depth_hints
