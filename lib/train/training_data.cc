#include "train/training_data.h"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <numeric>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <random>
#include <stdexcept>

#include "dataset/kitti_layout.h"
#include "dataset/split_list.h"
#include "image/image_io.h"
#include "image/pillow_resize.h"
#include "store/hint_store_reader.h"
#include "synthetic/synthetic_sequence.h"

namespace depth_hints {
namespace {

constexpr size_t kProblemsListed = 5;

// CV_8UC3 RGB at the training size, as float RGB in [0, 1] (resized like monodepth2's PIL
// ANTIALIAS resize).
cv::Mat LoadResized(const std::string& path, cv::Size size) {
  const cv::Mat rgb = ReadRgbImage(path);
  cv::Mat resized = rgb.size() == size ? rgb : PillowLanczosResize(rgb, size);
  cv::Mat result;
  resized.convertTo(result, CV_32FC3, 1.0 / 255.0);
  return result;
}

cv::Mat Gray(const cv::Mat& rgb) {
  cv::Mat gray;
  cv::transform(rgb, gray, cv::Matx13f(0.2989f, 0.587f, 0.114f));
  return gray;
}

cv::Mat Clamp01(const cv::Mat& image) {
  cv::Mat result = cv::max(image, 0.0);
  return cv::min(result, 1.0);
}

cv::Mat Blend(const cv::Mat& image, const cv::Mat& other, double factor) {
  cv::Mat result;
  cv::addWeighted(image, factor, other, 1.0 - factor, 0.0, result);
  return Clamp01(result);
}

// torchvision's ColorJitter(brightness 0.2, contrast 0.2, saturation 0.2, hue 0.1): the four
// adjustments with factors drawn uniformly, in a random order.
cv::Mat ColourJitter(const cv::Mat& rgb, std::mt19937_64& random) {
  std::uniform_real_distribution<double> factor(0.8, 1.2), hue_shift(-0.1, 0.1);
  std::array<int, 4> order = {0, 1, 2, 3};
  std::shuffle(order.begin(), order.end(), random);
  const double brightness = factor(random), contrast = factor(random), saturation = factor(random),
               hue = hue_shift(random);
  cv::Mat image = rgb.clone();
  for (int step : order) {
    if (step == 0) {
      image = Clamp01(image * brightness);
    } else if (step == 1) {
      const cv::Mat mean(image.size(), CV_32FC3, cv::Scalar::all(cv::mean(Gray(image))[0]));
      image = Blend(image, mean, contrast);
    } else if (step == 2) {
      cv::Mat gray3;
      cv::cvtColor(Gray(image), gray3, cv::COLOR_GRAY2RGB);
      image = Blend(image, gray3, saturation);
    } else {
      cv::Mat hsv;
      cv::cvtColor(image, hsv, cv::COLOR_RGB2HSV);  // float: hue in degrees [0, 360)
      std::vector<cv::Mat> channels;
      cv::split(hsv, channels);
      cv::Mat& h = channels[0];
      h += hue * 360.0;
      h.forEach<float>([](float& value, const int*) { value = std::fmod(value + 360.f, 360.f); });
      cv::merge(channels, hsv);
      cv::cvtColor(hsv, image, cv::COLOR_HSV2RGB);
      image = Clamp01(image);
    }
  }
  return image;
}

torch::Tensor ToChw(const cv::Mat& image) {
  const cv::Mat contiguous = image.isContinuous() ? image : image.clone();
  return torch::from_blob(contiguous.data, {image.rows, image.cols, image.channels()},
                          torch::kFloat32)
      .permute({2, 0, 1})
      .clone();
}

cv::Mat Flipped(const cv::Mat& image) {
  cv::Mat result;
  cv::flip(image, result, 1);
  return result;
}

std::string ListProblems(const std::string& path, const std::vector<std::string>& problems) {
  std::string message =
      fmt::format("{}: {} line(s) cannot be used for training:", path, problems.size());
  for (size_t i = 0; i < std::min(problems.size(), kProblemsListed); ++i) {
    message += "\n  " + problems[i];
  }
  if (problems.size() > kProblemsListed) {
    message += fmt::format("\n  ... and {} more", problems.size() - kProblemsListed);
  }
  return message;
}

}  // namespace

uint64_t MixSeed(std::initializer_list<uint64_t> values) {
  uint64_t state = 0x9e3779b97f4a7c15ULL;
  for (uint64_t value : values) {
    state += value + 0x9e3779b97f4a7c15ULL;
    uint64_t z = state;
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    state = z ^ (z >> 31);
  }
  return state;
}

TrainingSet::TrainingSet(const TrainingDataOptions& options) : options_(options) {
  if (options.size.width % 32 != 0 || options.size.height % 32 != 0 || options.size.area() == 0) {
    throw std::runtime_error(
        fmt::format("training size {}x{}: width and height must be positive multiples of 32",
                    options.size.width, options.size.height));
  }
  const SplitList split = ReadSplitList(options.split_path);
  if (!options.hint_store.empty()) {
    try {
      store_ = std::make_unique<HintStoreReader>(options.hint_store, options.min_hint_confidence);
    } catch (const std::exception& error) {
      throw std::runtime_error(error.what());
    }
  }
  std::vector<std::string> problems;
  for (const SplitLine& line : split.lines) {
    const std::string where = fmt::format("line {} '{}'", line.line_number, line.text);
    if (!line.id) {
      problems.push_back(fmt::format("{}: {}", where, line.error));
      continue;
    }
    const ImageId& id = *line.id;
    const auto base = FindKittiImage(options.kitti_root, id.sequence, id.frame, id.side);
    const auto other =
        FindKittiImage(options.kitti_root, id.sequence, id.frame, OtherSide(id.side));
    if (!base || !other) {
      problems.push_back(fmt::format("{}: no {} image {}.png/.jpg", where,
                                     base ? "stereo partner" : "base",
                                     KittiImageStem(options.kitti_root, id.sequence, id.frame,
                                                    base ? OtherSide(id.side) : id.side)));
      continue;
    }
    size_t row = 0;
    if (store_) {
      const auto found = store_->Find(id);
      if (!found) {
        problems.push_back(fmt::format("{}: not in the hint store {}", where, options.hint_store));
        continue;
      }
      if (store_->record(*found).status != ImageStatus::kDone) {
        problems.push_back(fmt::format("{}: the hint store {} has no finished hint ({})", where,
                                       options.hint_store, store_->record(*found).error));
        continue;
      }
      row = *found;
    }
    images_.push_back(id);
    base_paths_.push_back(*base);
    other_paths_.push_back(*other);
    store_rows_.push_back(row);
  }
  if (!problems.empty()) throw std::runtime_error(ListProblems(options.split_path, problems));
  if (images_.empty()) {
    throw std::runtime_error(fmt::format("{}: the split list names no image", options.split_path));
  }
  for (const ImageId& id : images_) {
    const std::filesystem::path path = std::filesystem::path(options.kitti_root) / id.sequence /
                                       ThinMaskFolder(id.side) / (FrameFileStem(id.frame) + ".png");
    if (!std::filesystem::exists(path)) break;
    thin_paths_.push_back(path.string());
  }
  if (thin_paths_.size() != images_.size()) thin_paths_.clear();
}

TrainingSet::~TrainingSet() = default;

TrainingExample TrainingSet::Load(size_t index, uint64_t augmentation_seed) const {
  std::mt19937_64 random(augmentation_seed);
  std::bernoulli_distribution coin(0.5);
  const bool flip = options_.flip && coin(random);
  const bool jitter = options_.colour_jitter && coin(random);

  cv::Mat target = LoadResized(base_paths_[index], options_.size);
  cv::Mat source = LoadResized(other_paths_[index], options_.size);
  cv::Mat hint;
  if (store_) {
    std::lock_guard<std::mutex> lock(store_mutex_);
    hint = store_->ReadDepth(store_rows_[index], options_.size);
  } else {
    hint = cv::Mat::zeros(options_.size, CV_32FC1);
  }
  cv::Mat thin;
  if (has_thin_masks()) {
    const cv::Mat mask = cv::imread(thin_paths_[index], cv::IMREAD_GRAYSCALE);
    if (mask.empty()) {
      throw std::runtime_error(thin_paths_[index] + ": not a readable thin-structure mask");
    }
    cv::resize(mask > 0, thin, options_.size, 0, 0, cv::INTER_NEAREST);
    thin.convertTo(thin, CV_32FC1, 1.0 / 255.0);
  }
  // The hint is flipped after its resize, like the images: flipping before the nearest resize
  // (not centre-aligned), as the reference does, shifts it by up to a pixel against them.
  if (flip) {
    target = Flipped(target);
    source = Flipped(source);
    hint = Flipped(hint);
    if (!thin.empty()) thin = Flipped(thin);
  }
  TrainingExample example;
  example.target = ToChw(target);
  example.source = ToChw(source);
  example.network_input = jitter ? ToChw(ColourJitter(target, random)) : example.target;
  example.hint = ToChw(hint);
  if (!thin.empty()) example.thin = ToChw(thin);
  const float side_sign = images_[index].side == Side::kLeft ? -1.f : 1.f;
  example.baseline = side_sign * (flip ? -1.f : 1.f) * 0.1f;
  return example;
}

BatchLoader::BatchLoader(const TrainingSet& set, int batch_size, uint64_t seed, int prefetch)
    : set_(set), batch_size_(batch_size), seed_(seed), prefetch_(std::max(1, prefetch)) {
  if (batch_size < 1 || static_cast<size_t>(batch_size) > set.size()) {
    throw std::runtime_error(
        fmt::format("batch size {} needs 1 to {} (the training images)", batch_size, set.size()));
  }
}

BatchLoader::~BatchLoader() {
  for (auto& pending : in_flight_) pending.wait();
}

int64_t BatchLoader::batches_per_epoch() const {
  return static_cast<int64_t>(set_.size()) / batch_size_;
}

void BatchLoader::StartEpoch(int epoch, int64_t first_batch) {
  for (auto& pending : in_flight_) pending.wait();
  in_flight_.clear();
  epoch_ = epoch;
  next_to_load_ = first_batch;
  Refill();
}

void BatchLoader::Refill() {
  while (static_cast<int>(in_flight_.size()) < prefetch_ && next_to_load_ < batches_per_epoch()) {
    in_flight_.push_back(
        std::async(std::launch::async, &BatchLoader::LoadBatch, this, epoch_, next_to_load_));
    ++next_to_load_;
  }
}

bool BatchLoader::Next(TrainingBatch* batch) {
  if (in_flight_.empty()) return false;
  const auto start = std::chrono::steady_clock::now();
  *batch = in_flight_.front().get();
  wait_seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  in_flight_.pop_front();
  Refill();
  return true;
}

TrainingBatch BatchLoader::LoadBatch(int epoch, int64_t batch) const {
  std::vector<size_t> order(set_.size());
  std::iota(order.begin(), order.end(), 0);
  std::mt19937_64 random(MixSeed({seed_, static_cast<uint64_t>(epoch)}));
  std::shuffle(order.begin(), order.end(), random);

  std::vector<torch::Tensor> inputs, targets, sources, hints, thins;
  std::vector<float> baselines;
  for (int i = 0; i < batch_size_; ++i) {
    const size_t index = order[static_cast<size_t>(batch * batch_size_ + i)];
    TrainingExample example =
        set_.Load(index, MixSeed({seed_, static_cast<uint64_t>(epoch), index}));
    inputs.push_back(example.network_input);
    targets.push_back(example.target);
    sources.push_back(example.source);
    hints.push_back(example.hint);
    if (example.thin.defined()) thins.push_back(example.thin);
    baselines.push_back(example.baseline);
  }
  TrainingBatch result;
  result.network_input = torch::stack(inputs);
  result.stereo.target = torch::stack(targets);
  result.stereo.source = torch::stack(sources);
  result.stereo.hint = torch::stack(hints);
  if (!thins.empty()) result.stereo.thin = torch::stack(thins);
  result.stereo.baseline = torch::tensor(baselines);
  return result;
}

}  // namespace depth_hints
