#include "train/trainer.h"

#include <fmt/format.h>
#include <zlib.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <optional>
#include <stdexcept>
#include <thread>
#include <vector>

#include "util/output_file.h"
#include "dataset/input_text.h"
#include "util/progress.h"
#include "util/timing.h"

namespace depth_hints {
namespace {

using Clock = std::chrono::steady_clock;

constexpr int kShareWindowSteps = 10;  // steps averaged for the start / end hint-used share

void WriteConfig(torch::serialize::OutputArchive& archive, const TrainerConfig& c) {
  archive.write("width", c10::IValue(static_cast<int64_t>(c.size.width)));
  archive.write("height", c10::IValue(static_cast<int64_t>(c.size.height)));
  archive.write("loss", c10::IValue(LossKindName(c.loss.kind)));
  archive.write("automask", c10::IValue(c.loss.automask));
  archive.write("smoothness", c10::IValue(c.loss.smoothness));
  archive.write("mask", c10::IValue(HintMaskRuleName(c.loss.mask)));
  archive.write("batch_size", c10::IValue(static_cast<int64_t>(c.batch_size)));
  archive.write("learning_rate", c10::IValue(c.learning_rate));
  archive.write("lr_step_epochs", c10::IValue(static_cast<int64_t>(c.lr_step_epochs)));
  archive.write("lr_gamma", c10::IValue(c.lr_gamma));
  archive.write("seed", c10::IValue(static_cast<int64_t>(c.seed)));
  archive.write("encoder_weights", c10::IValue(c.encoder_weights));
}

c10::IValue ReadValue(torch::serialize::InputArchive& archive, const std::string& key) {
  c10::IValue value;
  archive.read(key, value);
  return value;
}

TrainerConfig ReadConfig(torch::serialize::InputArchive& archive) {
  TrainerConfig c;
  c.size = cv::Size(static_cast<int>(ReadValue(archive, "width").toInt()),
                    static_cast<int>(ReadValue(archive, "height").toInt()));
  c.loss.kind = ParseLossKind(ReadValue(archive, "loss").toStringRef());
  c.loss.automask = ReadValue(archive, "automask").toBool();
  c.loss.smoothness = ReadValue(archive, "smoothness").toDouble();
  c10::IValue mask;  // absent from checkpoints made before the option: ours
  if (archive.try_read("mask", mask)) c.loss.mask = ParseHintMaskRule(mask.toStringRef());
  c.batch_size = static_cast<int>(ReadValue(archive, "batch_size").toInt());
  c.learning_rate = ReadValue(archive, "learning_rate").toDouble();
  c.lr_step_epochs = static_cast<int>(ReadValue(archive, "lr_step_epochs").toInt());
  c.lr_gamma = ReadValue(archive, "lr_gamma").toDouble();
  c.seed = static_cast<uint64_t>(ReadValue(archive, "seed").toInt());
  c.encoder_weights = ReadValue(archive, "encoder_weights").toStringRef();
  return c;
}

[[noreturn]] void FailCheckpoint(const std::string& path, const std::string& problem) {
  throw std::runtime_error(fmt::format("{}: {}; resume from another checkpoint", path, problem));
}

template <typename T>
T LittleEndian(const unsigned char* bytes) {
  T value = 0;
  for (size_t i = 0; i < sizeof(T); ++i) value |= static_cast<T>(bytes[i]) << (8 * i);
  return value;
}

// The CRC-32 of what a zip record holds: its `stored_size` bytes at `offset` as they are
// (method 0), or what they inflate to (method 8, which must be `plain_size` bytes); nullopt when
// they cannot be read or do not inflate whole. Reads 1 MiB at a time.
std::optional<uLong> RecordCrc(std::ifstream& file, uint64_t offset, uint64_t stored_size,
                               int method, uint64_t plain_size) {
  std::vector<char> block(size_t{1} << 20), plain(size_t{1} << 16);
  z_stream inflater{};
  if (method == 8 && inflateInit2(&inflater, -MAX_WBITS) != Z_OK) return std::nullopt;
  uLong crc = crc32(0L, Z_NULL, 0);
  uint64_t inflated_size = 0;
  int status = method == 0 ? Z_STREAM_END : Z_OK;
  file.seekg(static_cast<std::streamoff>(offset));
  for (uint64_t left = stored_size; left > 0 && file;) {
    const size_t size = static_cast<size_t>(std::min<uint64_t>(left, block.size()));
    if (!file.read(block.data(), static_cast<std::streamsize>(size))) break;
    left -= size;
    if (method == 0) {
      crc = crc32(crc, reinterpret_cast<const Bytef*>(block.data()), static_cast<uInt>(size));
      continue;
    }
    inflater.next_in = reinterpret_cast<Bytef*>(block.data());
    inflater.avail_in = static_cast<uInt>(size);
    while (inflater.avail_in > 0 && status == Z_OK) {
      inflater.next_out = reinterpret_cast<Bytef*>(plain.data());
      inflater.avail_out = static_cast<uInt>(plain.size());
      status = inflate(&inflater, Z_NO_FLUSH);
      const size_t produced = plain.size() - inflater.avail_out;
      crc = crc32(crc, reinterpret_cast<const Bytef*>(plain.data()), static_cast<uInt>(produced));
      inflated_size += produced;
    }
  }
  if (method == 8) inflateEnd(&inflater);
  const bool whole = file && status == Z_STREAM_END && (method == 0 || inflated_size == plain_size);
  return whole ? std::optional<uLong>(crc) : std::nullopt;
}

// A checkpoint is a zip archive of stored (and a few deflated) records, each with the CRC-32 the
// writer computed; LibTorch does not check them when it loads one, so a flipped bit would be
// trained on. Checks every record against its CRC, reading 1 MiB at a time.
void CheckCheckpointCrcs(const std::string& path) {
  std::ifstream file(path, std::ios::binary);
  if (!file) FailCheckpoint(path, "cannot open the checkpoint");
  file.seekg(0, std::ios::end);
  const auto file_size = static_cast<uint64_t>(std::max<std::streamoff>(file.tellg(), 0));
  const auto read_at = [&](uint64_t offset, void* out, size_t size) {
    file.seekg(static_cast<std::streamoff>(offset));
    file.read(static_cast<char*>(out), static_cast<std::streamsize>(size));
    return static_cast<bool>(file);
  };
  // The end-of-central-directory record: 22 bytes and a comment of at most 64 KiB.
  const uint64_t tail_size = std::min<uint64_t>(file_size, 22 + 65535);
  std::vector<unsigned char> tail(tail_size);
  if (tail_size < 22 || !read_at(file_size - tail_size, tail.data(), tail.size())) {
    FailCheckpoint(path, "not a checkpoint (too short for a zip archive)");
  }
  size_t end = tail_size - 22 + 1;
  while (end-- > 0 && LittleEndian<uint32_t>(&tail[end]) != 0x06054b50u) {
  }
  if (end == static_cast<size_t>(-1)) FailCheckpoint(path, "not a checkpoint (no zip directory)");
  const auto records = LittleEndian<uint16_t>(&tail[end + 10]);
  const auto directory_size = LittleEndian<uint32_t>(&tail[end + 12]);
  const auto directory_offset = LittleEndian<uint32_t>(&tail[end + 16]);
  if (uint64_t{directory_offset} + directory_size > file_size) {
    FailCheckpoint(path, "damaged checkpoint (its zip directory lies beyond the end of the file)");
  }
  std::vector<unsigned char> directory(directory_size);
  if (!read_at(directory_offset, directory.data(), directory.size())) {
    FailCheckpoint(path, "cannot read the checkpoint's zip directory");
  }
  size_t at = 0;
  for (uint32_t record = 0; record < records; ++record) {
    if (at + 46 > directory.size() || LittleEndian<uint32_t>(&directory[at]) != 0x02014b50u) {
      FailCheckpoint(path, "damaged checkpoint (a zip directory entry is broken)");
    }
    const unsigned char* entry = &directory[at];
    const auto method = LittleEndian<uint16_t>(entry + 10);
    const auto crc = LittleEndian<uint32_t>(entry + 16);
    const auto stored_size = LittleEndian<uint32_t>(entry + 20);
    const auto plain_size = LittleEndian<uint32_t>(entry + 24);
    const size_t name_size = LittleEndian<uint16_t>(entry + 28);
    const size_t extra_size = LittleEndian<uint16_t>(entry + 30);
    const size_t comment_size = LittleEndian<uint16_t>(entry + 32);
    const auto header_offset = LittleEndian<uint32_t>(entry + 42);
    if (at + 46 + name_size > directory.size()) {
      FailCheckpoint(path, "damaged checkpoint (a zip directory entry is broken)");
    }
    const std::string name(reinterpret_cast<const char*>(entry + 46), name_size);
    unsigned char header[30];
    if ((method != 0 && method != 8) || !read_at(header_offset, header, sizeof(header)) ||
        LittleEndian<uint32_t>(header) != 0x04034b50u) {
      FailCheckpoint(path, fmt::format("damaged checkpoint (record {} is not where its zip "
                                       "directory says, or of an unknown compression)",
                                       ShortText(name, 80)));
    }
    const uint64_t offset = uint64_t{header_offset} + 30 + LittleEndian<uint16_t>(header + 26) +
                            LittleEndian<uint16_t>(header + 28);
    if (offset + stored_size > file_size) {
      FailCheckpoint(path, fmt::format("truncated checkpoint (record {} ends beyond the file)",
                                       ShortText(name, 80)));
    }
    const std::optional<uLong> actual = RecordCrc(file, offset, stored_size, method, plain_size);
    if (!actual) {
      FailCheckpoint(path, fmt::format("damaged checkpoint (record {} cannot be read whole)",
                                       ShortText(name, 80)));
    }
    if (*actual != crc) {
      FailCheckpoint(path, fmt::format("damaged checkpoint (record {} does not match its CRC-32)",
                                       ShortText(name, 80)));
    }
    at += 46 + name_size + extra_size + comment_size;
  }
}

// Throws unless every weight of `network` and every moment of `optimizer` (when given) is
// finite: NaN or infinite weights would crash LibTorch or train on nothing.
void CheckFiniteWeights(const std::string& path, DepthNetwork& network,
                        const torch::optim::Adam* optimizer) {
  torch::NoGradGuard no_grad;
  const auto check = [&](const torch::Tensor& tensor, const std::string& name) {
    if (tensor.defined() && tensor.is_floating_point() &&
        !torch::isfinite(tensor).all().item<bool>()) {
      FailCheckpoint(path, fmt::format("its {} holds NaN or infinite values", name));
    }
  };
  for (const auto& item : network->named_parameters()) check(item.value(), "weight " + item.key());
  for (const auto& item : network->named_buffers()) check(item.value(), "buffer " + item.key());
  if (optimizer == nullptr) return;
  for (const auto& [key, state] : optimizer->state()) {
    const auto& adam = static_cast<const torch::optim::AdamParamState&>(*state);
    check(adam.exp_avg(), "optimiser moment");
    check(adam.exp_avg_sq(), "optimiser moment");
  }
}

torch::serialize::InputArchive OpenCheckpoint(const std::string& path) {
  CheckCheckpointCrcs(path);
  torch::serialize::InputArchive archive;
  try {
    archive.load_from(path);
  } catch (const c10::Error& error) {
    throw std::runtime_error(
        fmt::format("{}: not a readable checkpoint ({})", path, error.what_without_backtrace()));
  }
  return archive;
}

template <typename Action>
auto CheckpointPart(const std::string& path, Action action) {
  try {
    return action();
  } catch (const c10::Error& error) {
    throw std::runtime_error(
        fmt::format("{}: not a depth-hints checkpoint ({})", path, error.what_without_backtrace()));
  }
}

// Throws when an option in `given` (as TrainOptions::given_options names them) has a value in
// `wanted` other than the one the checkpoint at `path` was trained with (`trained`).
void CheckResumedOptions(const std::string& path, const TrainerConfig& trained,
                         const TrainerConfig& wanted, const std::vector<std::string>& given) {
  const auto text = [](const TrainerConfig& c, const std::string& option) -> std::string {
    if (option == "--size") return fmt::format("{}x{}", c.size.width, c.size.height);
    if (option == "--batch") return std::to_string(c.batch_size);
    if (option == "--loss") return LossKindName(c.loss.kind);
    if (option == "--mask") return HintMaskRuleName(c.loss.mask);
    if (option == "--lr") return fmt::format("{}", c.learning_rate);
    if (option == "--lr-step") return std::to_string(c.lr_step_epochs);
    if (option == "--lr-gamma") return fmt::format("{}", c.lr_gamma);
    if (option == "--seed") return std::to_string(c.seed);
    if (option == "--smoothness") return fmt::format("{}", c.loss.smoothness);
    if (option == "--no-automask") return c.loss.automask ? "automasking" : "no automasking";
    throw std::logic_error("no trainer option " + option);
  };
  for (const std::string& option : given) {
    const std::string now = text(wanted, option), then = text(trained, option);
    if (now != then) {
      throw std::runtime_error(fmt::format(
          "{}: {} gives {}, but this checkpoint was trained with {}: a resumed run keeps the "
          "options it started with; drop {} to resume, or train afresh into another folder",
          path, option, now, then, option));
    }
  }
}

// What the progress line says besides the step count, rate and ETA.
std::string ProgressDetail(int epoch, int epochs, double loss, double hint_share) {
  return fmt::format("epoch {}/{}, loss {:.4f}, hint used {:.1f}%", epoch, epochs, loss,
                     100 * hint_share);
}

nlohmann::json EpochJson(const EpochLog& e) {
  return {{"epoch", e.epoch},
          {"steps", e.steps},
          {"loss", e.loss},
          {"reprojection", e.reprojection},
          {"hint", e.hint},
          {"smoothness", e.smoothness},
          {"hint_used_share", e.hint_used_share},
          {"hint_coverage", e.hint_coverage},
          {"thin_hint_used_share", e.thin_hint_used_share},
          {"learning_rate", e.learning_rate},
          {"seconds", e.seconds},
          {"images_per_second", e.images_per_second},
          {"data_wait_share", e.data_wait_share}};
}

// The output rule inside a training folder already checked to be this run's: its files are
// replaced (a checkpoint by the next), never an input, never through a symbolic link.
OutputRule RunFolderRule(const std::string& out_dir, const FileSet* inputs = nullptr) {
  OutputRule rule;
  rule.job = JobIdentity("train", out_dir);
  rule.overwrite = true;
  rule.inputs = inputs;
  return rule;
}

}  // namespace

void SetTorchThreads(int threads) {
  const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  torch::set_num_threads(threads > 0 ? threads : cores);
}

Trainer::Trainer(const TrainerConfig& config)
    : config_(config), camera_(HintCamera::Reference(config.size.width, config.size.height)) {
  if (config.size.width % 32 != 0 || config.size.height % 32 != 0) {
    throw std::runtime_error(fmt::format("training size {}x{}: must be multiples of 32",
                                         config.size.width, config.size.height));
  }
  torch::manual_seed(config.seed);
  network_ = DepthNetwork();
  if (!config.encoder_weights.empty()) LoadEncoderWeights(network_, config.encoder_weights);
  optimizer_ = std::make_unique<torch::optim::Adam>(
      network_->parameters(), torch::optim::AdamOptions(config.learning_rate));
}

std::unique_ptr<Trainer> Trainer::FromCheckpoint(const std::string& path) {
  torch::serialize::InputArchive archive = OpenCheckpoint(path);
  return CheckpointPart(path, [&] {
    torch::serialize::InputArchive config_archive, network_archive, optimizer_archive;
    archive.read("config", config_archive);
    TrainerConfig config = ReadConfig(config_archive);
    config.encoder_weights.clear();  // the weights come from the checkpoint
    auto trainer = std::make_unique<Trainer>(config);
    archive.read("network", network_archive);
    trainer->network_->load(network_archive);
    archive.read("optimizer", optimizer_archive);
    trainer->optimizer_->load(optimizer_archive);
    trainer->step_ = ReadValue(archive, "step").toInt();
    trainer->SetPosition(static_cast<int>(ReadValue(archive, "epoch").toInt()),
                         ReadValue(archive, "next_batch").toInt());
    trainer->config_.encoder_weights = ReadConfig(config_archive).encoder_weights;
    CheckFiniteWeights(path, trainer->network_, trainer->optimizer_.get());
    return trainer;
  });
}

void Trainer::Save(const std::string& path) const {
  torch::serialize::OutputArchive archive, config_archive, network_archive, optimizer_archive;
  WriteConfig(config_archive, config_);
  archive.write("config", config_archive);
  network_->save(network_archive);
  archive.write("network", network_archive);
  optimizer_->save(optimizer_archive);
  archive.write("optimizer", optimizer_archive);
  archive.write("step", c10::IValue(step_));
  archive.write("epoch", c10::IValue(static_cast<int64_t>(epoch_)));
  archive.write("next_batch", c10::IValue(next_batch_));
  // Serialised in memory (LibTorch aborts on a failed file write), then written beside, synced
  // and renamed (the output rule): neither a full disk, a kill nor a power cut leaves a broken
  // checkpoint under `path`.
  std::ostringstream bytes;
  try {
    archive.save_to(bytes);
  } catch (const c10::Error& error) {
    throw std::runtime_error(
        fmt::format("{}: cannot write the checkpoint ({})", path, error.what_without_backtrace()));
  }
  WriteOutputFile(path, bytes.str(),
                  RunFolderRule(std::filesystem::path(path).parent_path().string()));
}

void Trainer::SetPosition(int epoch, int64_t next_batch) {
  epoch_ = epoch;
  next_batch_ = next_batch;
}

double Trainer::LearningRate() const {
  const int steps_down = config_.lr_step_epochs > 0 ? epoch_ / config_.lr_step_epochs : 0;
  return config_.learning_rate * std::pow(config_.lr_gamma, steps_down);
}

StepResult Trainer::Step(const TrainingBatch& batch) {
  const auto start = Clock::now();
  torch::manual_seed(MixSeed({config_.seed, static_cast<uint64_t>(step_)}) >> 1);
  for (auto& group : optimizer_->param_groups()) {
    static_cast<torch::optim::AdamOptions&>(group.options()).lr(LearningRate());
  }
  network_->train();
  optimizer_->zero_grad();
  const LossTerms terms =
      ComputeLosses(network_->forward(batch.network_input), batch.stereo, camera_, config_.loss);
  terms.total.backward();
  optimizer_->step();
  ++step_;
  ++next_batch_;
  StepResult result;
  result.total = terms.total.item<double>();
  result.reprojection = terms.reprojection.item<double>();
  result.hint = terms.hint.item<double>();
  result.smoothness = terms.smoothness.item<double>();
  result.hint_used_pixels = terms.hint_used_pixels.item<double>();
  result.hint_valid_pixels = terms.hint_valid_pixels.item<double>();
  result.thin_hint_used_pixels = terms.thin_hint_used_pixels.item<double>();
  result.thin_hint_valid_pixels = terms.thin_hint_valid_pixels.item<double>();
  result.seconds = SecondsSince(start);
  return result;
}

DepthNetwork LoadCheckpointNetwork(const std::string& path, cv::Size* size) {
  torch::serialize::InputArchive archive = OpenCheckpoint(path);
  return CheckpointPart(path, [&] {
    torch::serialize::InputArchive config_archive, network_archive;
    archive.read("config", config_archive);
    const TrainerConfig config = ReadConfig(config_archive);
    if (size != nullptr) *size = config.size;
    DepthNetwork network;
    archive.read("network", network_archive);
    network->load(network_archive);
    network->eval();
    CheckFiniteWeights(path, network, nullptr);
    return network;
  });
}

TrainSummary RunTraining(const TrainOptions& options, const TrainStopCheck& stop) {
  SetTorchThreads(options.threads);
  std::unique_ptr<Trainer> trainer = options.resume.empty()
                                         ? std::make_unique<Trainer>(options.trainer)
                                         : Trainer::FromCheckpoint(options.resume);
  if (!options.resume.empty()) {
    CheckResumedOptions(options.resume, trainer->config(), options.trainer, options.given_options);
  }
  const TrainerConfig& config = trainer->config();
  TrainingDataOptions data_options = options.data;
  data_options.size = config.size;
  if (UsesHints(config.loss.kind) && data_options.hint_store.empty()) {
    throw std::runtime_error(
        fmt::format("the {} loss needs a hint store", LossKindName(config.loss.kind)));
  }
  if (!UsesHints(config.loss.kind)) data_options.hint_store.clear();
  const TrainingSet set(data_options);
  BatchLoader loader(set, config.batch_size, config.seed, options.prefetch);
  if (options.out_dir.empty()) throw std::runtime_error("training needs an output folder");
  const std::filesystem::path out(options.out_dir);
  if (options.resume.empty() && !options.restart) {
    for (const char* file : {"last.pt", "train_log.jsonl", "train_summary.json"}) {
      std::error_code error;
      if (std::filesystem::symlink_status(out / file, error).type() !=
          std::filesystem::file_type::not_found) {
        throw std::runtime_error(fmt::format(
            "{} holds another training run (its {}): it is kept as it is; give --resume {} to "
            "continue it, --restart to start afresh over it, or another --out",
            options.out_dir, file, (out / "last.pt").string()));
      }
    }
  }
  std::filesystem::create_directories(options.out_dir);
  FileSet inputs;
  inputs.Add(options.data.split_path, "the split list");
  inputs.Add(options.data.hint_store, "the hint store");
  inputs.Add(options.resume, "the checkpoint resumed");
  // The log is appended to when resuming (and made anew otherwise), never through a link.
  for (const char* file : {"train_log.jsonl", "train_summary.json"}) {
    CheckOutputTarget((out / file).string(), RunFolderRule(options.out_dir, &inputs));
  }
  std::ofstream log(out / "train_log.jsonl",
                    options.resume.empty() ? std::ios::trunc : std::ios::app);
  if (!log)
    throw std::runtime_error(fmt::format("{}: cannot write: {}", (out / "train_log.jsonl").string(),
                                         std::strerror(errno)));

  const int64_t per_epoch = loader.batches_per_epoch();
  int64_t remaining =
      std::max<int64_t>(0, (options.epochs - trainer->epoch()) * per_epoch - trainer->next_batch());
  if (options.max_steps > 0) {
    remaining = std::min(remaining, std::max<int64_t>(0, options.max_steps - trainer->step()));
  }
  fmt::print(
      "train: {} images, batch {}, {}x{}, loss {}, {} steps per epoch, {} steps to run, "
      "{} torch threads\n",
      set.size(), config.batch_size, config.size.width, config.size.height,
      LossKindName(config.loss.kind), per_epoch, remaining, torch::get_num_threads());
  std::fflush(stdout);

  TrainSummary summary;
  summary.config = config;
  std::vector<double> shares;
  double step_seconds = 0;
  const auto run_start = Clock::now();
  ProgressReporter progress("train", static_cast<size_t>(remaining), stderr,
                            options.log_interval_seconds, 0, "steps");
  std::string last_path = (out / "last.pt").string();
  while (summary.steps < remaining && summary.interrupted_by == 0) {
    const int epoch = trainer->epoch();
    loader.StartEpoch(epoch, trainer->next_batch());
    EpochLog e;
    e.epoch = epoch + 1;
    e.learning_rate = trainer->LearningRate();
    double used = 0, valid = 0, pixels = 0, thin_used = 0, thin_valid = 0;
    const double wait_before = loader.wait_seconds();
    const auto epoch_start = Clock::now();
    TrainingBatch batch;
    while (summary.steps < remaining && loader.Next(&batch)) {
      const StepResult r = trainer->Step(batch);
      ++summary.steps;
      ++e.steps;
      step_seconds += r.seconds;
      e.loss += r.total, e.reprojection += r.reprojection, e.hint += r.hint;
      e.smoothness += r.smoothness;
      used += r.hint_used_pixels, valid += r.hint_valid_pixels;
      thin_used += r.thin_hint_used_pixels, thin_valid += r.thin_hint_valid_pixels;
      pixels += static_cast<double>(batch.stereo.hint.numel());
      shares.push_back(r.hint_valid_pixels > 0 ? r.hint_used_pixels / r.hint_valid_pixels : 0);
      if (!options.quiet) {
        progress.Update(static_cast<size_t>(summary.steps), 0,
                        ProgressDetail(e.epoch, options.epochs, r.total, shares.back()));
      }
      if (stop && (summary.interrupted_by = stop()) != 0) break;
    }
    const bool epoch_done = trainer->next_batch() >= per_epoch;
    if (epoch_done) trainer->SetPosition(epoch + 1, 0);
    if (e.steps > 0) {
      const double n = static_cast<double>(e.steps);
      e.loss /= n, e.reprojection /= n, e.hint /= n, e.smoothness /= n;
      e.hint_used_share = valid > 0 ? used / valid : 0;
      e.hint_coverage = pixels > 0 ? valid / pixels : 0;
      e.thin_hint_used_share = thin_valid > 0 ? thin_used / thin_valid : 0;
      e.seconds = SecondsSince(epoch_start);
      e.images_per_second = n * config.batch_size / e.seconds;
      e.data_wait_share = (loader.wait_seconds() - wait_before) / e.seconds;
      if (!options.quiet && summary.steps == remaining) {
        progress.Finish(static_cast<size_t>(summary.steps), 0, std::nullopt,
                        ProgressDetail(e.epoch, options.epochs, e.loss, e.hint_used_share));
      }
      fmt::print(
          "epoch {:>3}/{}: loss {:.4f} = reprojection {:.4f} + hint {:.4f} + smoothness {:.4f}; "
          "hint used at {:.1f}% of hinted pixels (hints cover {:.1f}%){}; lr {:.1e}; {} steps in "
          "{}, {:.2f} img/s, data wait {:.1f}%\n",
          e.epoch, options.epochs, e.loss, e.reprojection, e.hint, e.smoothness,
          100 * e.hint_used_share, 100 * e.hint_coverage,
          thin_valid > 0 ? fmt::format(", {:.1f}% on thin structures", 100 * e.thin_hint_used_share)
                         : "",
          e.learning_rate, e.steps, FormatDuration(e.seconds), e.images_per_second,
          100 * e.data_wait_share);
      std::fflush(stdout);
      log << EpochJson(e).dump() << "\n" << std::flush;
      if (!log) {
        throw std::runtime_error(fmt::format(
            "{}: cannot write: {}", (out / "train_log.jsonl").string(), std::strerror(errno)));
      }
      summary.epochs.push_back(e);
    }
    if (epoch_done) {
      const std::string epoch_path = (out / fmt::format("epoch_{:03d}.pt", epoch + 1)).string();
      trainer->Save(epoch_path);
      std::filesystem::copy_file(epoch_path, last_path + ".partial",
                                 std::filesystem::copy_options::overwrite_existing);
      PublishFile(last_path + ".partial", last_path);
      const int expired = epoch + 1 - options.keep_checkpoints;
      if (options.keep_checkpoints > 0 && expired > 0) {
        std::error_code ignored;  // a checkpoint removed by hand is no error
        std::filesystem::remove(out / fmt::format("epoch_{:03d}.pt", expired), ignored);
      }
    } else {
      trainer->Save(last_path);
    }
    summary.last_checkpoint = last_path;
  }
  summary.seconds = SecondsSince(run_start);
  if (summary.steps > 0) {
    const double n = static_cast<double>(summary.steps);
    summary.step_seconds = step_seconds / n;
    summary.images_per_second = n * config.batch_size / summary.seconds;
    summary.data_wait_share = loader.wait_seconds() / summary.seconds;
    const size_t window = std::min<size_t>(kShareWindowSteps, shares.size());
    for (size_t i = 0; i < window; ++i) {
      summary.hint_used_share_start += shares[i] / static_cast<double>(window);
      summary.hint_used_share_end += shares[shares.size() - 1 - i] / static_cast<double>(window);
    }
  }
  nlohmann::json json = {{"steps", summary.steps},
                         {"seconds", summary.seconds},
                         {"step_seconds", summary.step_seconds},
                         {"batch_size", config.batch_size},
                         {"width", config.size.width},
                         {"height", config.size.height},
                         {"loss", LossKindName(config.loss.kind)},
                         {"torch_threads", torch::get_num_threads()},
                         {"images_per_second", summary.images_per_second},
                         {"data_wait_share", summary.data_wait_share},
                         {"hint_used_share_start", summary.hint_used_share_start},
                         {"hint_used_share_end", summary.hint_used_share_end},
                         {"seed", config.seed},
                         {"mask", HintMaskRuleName(config.loss.mask)},
                         {"min_hint_confidence", data_options.min_hint_confidence},
                         {"last_checkpoint", summary.last_checkpoint},
                         {"epochs", nlohmann::json::array()}};
  for (const EpochLog& e : summary.epochs) json["epochs"].push_back(EpochJson(e));
  json["interrupted_by_signal"] = summary.interrupted_by;  // 0: it ran to the end
  const std::string summary_path = (out / "train_summary.json").string();
  WriteOutputFile(summary_path,
                  json.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n",
                  RunFolderRule(options.out_dir, &inputs));
  return summary;
}

double BenchmarkStep(const TrainerConfig& config, int steps, int warmup) {
  Trainer trainer(config);
  const int64_t b = config.batch_size, h = config.size.height, w = config.size.width;
  TrainingBatch batch;
  batch.stereo.target = torch::rand({b, 3, h, w});
  batch.stereo.source = torch::roll(batch.stereo.target, {2}, {3});
  batch.network_input = batch.stereo.target;
  batch.stereo.baseline = torch::full({b}, -0.1f);
  batch.stereo.hint = torch::rand({b, 1, h, w}) * 20 * (torch::rand({b, 1, h, w}) > 0.1);
  double seconds = 0;
  for (int i = 0; i < warmup + steps; ++i) {
    const StepResult r = trainer.Step(batch);
    if (i >= warmup) seconds += r.seconds;
  }
  return steps > 0 ? seconds / steps : 0;
}

}  // namespace depth_hints
