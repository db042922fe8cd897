#include "store/store_verify.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <optional>
#include <stdexcept>

#include "dataset/input_text.h"
#include "dataset/split_list.h"
#include "image/image_io.h"
#include "store/attribute_digest.h"
#include "store/hdf5_util.h"
#include "store/hint_consistency.h"
#include "store/hint_store.h"
#include "store/split_comparison.h"
#include "store/store_open.h"
#include "store/store_schema.h"
#include "store/store_shard.h"

namespace depth_hints {
namespace {

namespace fs = std::filesystem;

constexpr char kPartialSuffix[] = ".partial";
constexpr char kJournalSuffix[] = ".journal";
// Coverage is stored as float32 of a double share: they agree to well within this.
constexpr double kCoverageTolerance = 1e-6;
// Split-list differences listed one by one; the rest are counted in one more finding.
constexpr size_t kListedSplitDifferences = 20;

bool EndsWith(const std::string& text, const std::string& suffix) {
  return text.size() >= suffix.size() &&
         text.compare(text.size() - suffix.size(), suffix.size(), suffix) == 0;
}

// The index exactly as stored, so that bad values are reported rather than thrown.
struct RawIndex {
  std::vector<std::string> sequence, error, image_path;  // image_path: empty before schema 3
  std::vector<int32_t> frame, source_width, source_height;
  std::vector<float> coverage;
  std::vector<int8_t> status;
  std::vector<char> side;
  std::vector<float> fx, baseline, doffs;  // empty for a schema 1 store
};

template <typename T>
std::vector<T> ReadNumbers(const hdf5::Handle& column, size_t rows, const std::string& path) {
  std::vector<T> values(rows);
  hdf5::ReadColumn(column.get(), hdf5::TypeOf<T>::Memory(), values.data(), path);
  return values;
}

RawIndex ReadRawIndex(const store_schema::IndexDatasets& index, size_t rows,
                      const std::string& path) {
  RawIndex raw;
  raw.sequence = hdf5::ReadStringColumn(index.sequence.get(), path);
  raw.error = hdf5::ReadStringColumn(index.error.get(), path);
  if (index.image_path.get() != H5I_INVALID_HID) {
    raw.image_path = hdf5::ReadStringColumn(index.image_path.get(), path);
  }
  raw.frame = ReadNumbers<int32_t>(index.frame, rows, path);
  raw.source_width = ReadNumbers<int32_t>(index.source_width, rows, path);
  raw.source_height = ReadNumbers<int32_t>(index.source_height, rows, path);
  raw.coverage = ReadNumbers<float>(index.coverage, rows, path);
  raw.status = ReadNumbers<int8_t>(index.status, rows, path);
  raw.side.resize(rows);
  const hdf5::Handle side_type = hdf5::FixedStringType(1, path);
  hdf5::ReadColumn(index.side.get(), side_type.get(), raw.side.data(), path);
  if (index.fx.get() != H5I_INVALID_HID && index.baseline.get() != H5I_INVALID_HID &&
      index.doffs.get() != H5I_INVALID_HID) {
    raw.fx = ReadNumbers<float>(index.fx, rows, path);
    raw.baseline = ReadNumbers<float>(index.baseline, rows, path);
    raw.doffs = ReadNumbers<float>(index.doffs, rows, path);
  }
  return raw;
}

// A row's image in split-line form; a row made from a malformed split line keeps its raw text.
std::string RowName(const RawIndex& index, size_t row) {
  if (index.frame[row] < 0) return index.sequence[row];
  return fmt::format("{} {} {}", index.sequence[row], index.frame[row],
                     index.side[row] == '\0' ? '?' : index.side[row]);
}

class Verifier {
 public:
  Verifier(StoreVerification* result, const VerifyProgress& progress)
      : result_(*result), path_(result->path), progress_(progress) {}

  void Add(StoreHealth health, std::string image, std::string message) {
    result_.findings.push_back({health, std::move(image), std::move(message)});
  }

  // Checks the file; a problem that leaves nothing further to check throws StoreError.
  void CheckFile(const SplitList* split) {
    if (!CanOpenFile()) return;
    OpenedStore store = OpenStore(path_, false);
    CheckAttributes(store.file.get(), store.schema_version, store.attributes);
    confidence_ = std::move(store.confidence);
    // A .partial store is sealed when generate closes it; before HDF5 follows a reference.
    if (result_.partial) store.index.sealed = false;
    store_schema::CheckIndexStorage(store.index, path_);
    const RawIndex index = ReadRawIndex(store.index, store.rows, path_);
    try {
      store_schema::CheckIndexText(store.index, index.sequence, index.image_path, path_);
    } catch (const StoreError& error) {
      Add(StoreHealth::kDamaged, "", error.WithoutPath());
    }
    result_.rows = store.rows;
    CheckRows(index, store.attributes, store.disparity, store.setting);
    if (split != nullptr) CheckSplit(*split, store.attributes, store.shard, index);
  }

 private:
  // Whether HDF5 opens the file; when not, with the finding added.
  bool CanOpenFile() {
    try {
      hdf5::Handle(H5Fopen(path_.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose, path_,
                   "HDF5 cannot open it");
      return true;
    } catch (const StoreError& error) {
      if (result_.partial) {
        Add(StoreHealth::kIncomplete, "",
            "the generate that wrote it was stopped before it flushed the file, so it cannot be "
            "read: " +
                error.InnermostCause());
      } else {
        Add(StoreHealth::kDamaged, "",
            "HDF5 cannot open it, it is truncated or not an HDF5 file: " + error.InnermostCause());
      }
      return false;
    }
  }

  // The attributes beyond OpenStore's checks, and their digest, each problem a finding.
  void CheckAttributes(hid_t file, int schema_version, const StoreAttributes& attributes) {
    try {
      CheckAttributesDigest(file, schema_version >= 4, path_);
    } catch (const StoreError& error) {
      Add(StoreHealth::kDamaged, "", error.WithoutPath());
    }
    const std::vector<SweepSetting>& settings = attributes.sweep.settings;
    if (settings.empty() || settings.size() >= kHoleSetting) {
      Add(StoreHealth::kDamaged, "",
          fmt::format("bad attributes: the sweep has {} settings (1 to {} expected)",
                      settings.size(), kHoleSetting - 1));
    }
    for (const SweepSetting& setting : settings) {
      if (setting.block_size <= 0 || setting.num_disparities <= 0 ||
          setting.num_disparities % 16 != 0) {
        Add(StoreHealth::kDamaged, "",
            fmt::format("bad attributes: sweep setting {}x{} is not a valid SGBM setting",
                        setting.block_size, setting.num_disparities));
      }
    }
    const std::string& sha = attributes.split_sha256;
    if (sha.size() != 64 || sha.find_first_not_of("0123456789abcdef") != std::string::npos) {
      Add(StoreHealth::kDamaged, "",
          fmt::format("bad attributes: split_sha256 '{}' is not a hex SHA-256", sha));
    }
    for (const char* name : {"align_corners", "created_utc"}) {
      if (!hdf5::HasAttribute(file, name, path_)) {
        Add(StoreHealth::kDamaged, "", fmt::format("bad attributes: '{}' is missing", name));
      }
    }
  }

  void CheckRows(const RawIndex& index, const StoreAttributes& attributes,
                 const hdf5::Handle& disparity, const hdf5::Handle& setting) {
    std::vector<size_t> pending;
    const size_t rows = index.status.size();
    std::unordered_map<std::string, size_t> row_of_name;
    for (size_t row = 0; row < rows; ++row) {
      const std::string name = RowName(index, row);
      const int8_t status = index.status[row];
      if (!index.fx.empty()) {
        const float fx = index.fx[row], baseline = index.baseline[row], doffs = index.doffs[row];
        const bool calibrated = !std::isnan(fx) || !std::isnan(baseline) || !std::isnan(doffs);
        const std::string problem = calibrated ? CalibrationProblem(fx, baseline, doffs) : "";
        if (!problem.empty()) {
          Add(StoreHealth::kDamaged, ShortText(name),
              fmt::format("row {}: its calibration (fx {}, baseline {}, doffs {}) cannot be used: "
                          "{}",
                          row, fx, baseline, doffs, problem));
        }
      }
      if (index.frame[row] >= 0) {
        const std::string unsafe = UnsafeNameReason(index.sequence[row]);
        if (!unsafe.empty()) {
          Add(StoreHealth::kDamaged, ShortText(name),
              fmt::format("row {}: its sequence '{}' cannot be a folder name: {}", row,
                          ShortText(index.sequence[row]), unsafe));
        }
        const auto [first, is_new] = row_of_name.emplace(name, row);
        if (!is_new) {
          Add(StoreHealth::kDamaged, ShortText(name),
              fmt::format("row {} lists the same image as row {}", row, first->second));
        }
      }
      if (index.side[row] != 'l' && index.side[row] != 'r') {
        Add(StoreHealth::kDamaged, name,
            fmt::format("row {}: index side is '{}', not l or r", row, index.side[row]));
      }
      if (status == static_cast<int8_t>(ImageStatus::kPending)) {
        pending.push_back(row);
      } else if (status == static_cast<int8_t>(ImageStatus::kFailed)) {
        ++result_.failed;
        Add(StoreHealth::kSomeFailed, name,
            index.error[row].empty() ? "failed, no reason recorded"
                                     : "failed: " + index.error[row]);
      } else if (status == static_cast<int8_t>(ImageStatus::kDone)) {
        ++result_.done;
        CheckDoneRow(row, name, index, attributes, disparity, setting);
      } else {
        Add(StoreHealth::kDamaged, name,
            fmt::format("row {}: index status is {}, not 0 (pending), 1 (done) or 2 (failed)", row,
                        status));
      }
      if (progress_) progress_(row + 1, rows);
    }
    result_.pending = pending.size();
    if (!pending.empty()) {
      Add(StoreHealth::kIncomplete, "",
          fmt::format("{} of {} images are pending (never generated), the first row {} ({})",
                      pending.size(), rows, pending.front(), RowName(index, pending.front())));
    }
  }

  void CheckDoneRow(size_t row, const std::string& name, const RawIndex& index,
                    const StoreAttributes& attributes, const hdf5::Handle& disparity_dataset,
                    const hdf5::Handle& setting_dataset) {
    if (index.frame[row] < 0) {
      Add(StoreHealth::kDamaged, name,
          fmt::format("row {}: marked done, but its split line has no valid image", row));
      return;
    }
    if (index.source_width[row] <= 0 || index.source_height[row] <= 0) {
      Add(StoreHealth::kDamaged, name,
          fmt::format("row {}: index source size is {}x{}", row, index.source_width[row],
                      index.source_height[row]));
    }
    const cv::Size size(attributes.camera.width, attributes.camera.height);
    const bool have_disparity = HasChunk(disparity_dataset, row, name, "disparity");
    const bool have_setting = HasChunk(setting_dataset, row, name, "setting");
    if (!have_disparity || !have_setting) return;
    cv::Mat disparity, setting;
    try {
      disparity = ReadImage(disparity_dataset, H5T_NATIVE_INT16, CV_16SC1, row, size, "disparity");
      setting = ReadImage(setting_dataset, H5T_NATIVE_UINT8, CV_8UC1, row, size, "setting");
    } catch (const StoreError& error) {
      Add(StoreHealth::kDamaged, name, error.WithoutPath());
      return;
    }
    CheckHint(row, name, index.coverage[row], disparity, setting, attributes);
    if (confidence_.get() != H5I_INVALID_HID) CheckConfidence(row, name, disparity, size);
  }

  // The confidence of a done row: readable, 0 exactly where there is no hint.
  void CheckConfidence(size_t row, const std::string& name, const cv::Mat& disparity,
                       cv::Size size) {
    if (!HasChunk(confidence_, row, name, store_schema::kConfidenceDataset)) return;
    cv::Mat confidence;
    try {
      confidence = ReadImage(confidence_, H5T_NATIVE_UINT8, CV_8UC1, row, size,
                             store_schema::kConfidenceDataset);
    } catch (const StoreError& error) {
      Add(StoreHealth::kDamaged, name, error.WithoutPath());
      return;
    }
    const int mismatched = cv::countNonZero((confidence == 0) != (disparity <= 0));
    if (mismatched > 0) {
      Add(StoreHealth::kDamaged, name,
          fmt::format("row {}: the confidence is 0 where there is a hint or not 0 where there "
                      "is none at {} pixels",
                      row, mismatched));
    }
  }

  // Whether the chunk of `row` exists in /hints/`dataset_name`; adds the finding when not.
  bool HasChunk(const hdf5::Handle& dataset, size_t row, const std::string& name,
                const char* dataset_name) {
    if (!hdf5::HasChunk(dataset.get(), row)) {
      Add(StoreHealth::kDamaged, name,
          fmt::format("row {}: marked done, but /hints/{} has no chunk for it", row, dataset_name));
      return false;
    }
    return true;
  }

  // Reads image `row` of a [N,H,W] dataset through its filters (so a corrupt chunk fails here).
  cv::Mat ReadImage(const hdf5::Handle& dataset, hid_t memory_type, int cv_type, size_t row,
                    cv::Size size, const char* dataset_name) const {
    const std::string what =
        fmt::format("row {}: its chunk of /hints/{} cannot be read", row, dataset_name);
    cv::Mat image(size, cv_type);
    hdf5::ReadImageRow(dataset.get(), memory_type, row, size.height, size.width, image.data, path_,
                       what);
    return image;
  }

  // The hint against itself (CheckHintConsistency) and its index entry's coverage.
  void CheckHint(size_t row, const std::string& name, float index_coverage,
                 const cv::Mat& disparity, const cv::Mat& setting,
                 const StoreAttributes& attributes) {
    const HintConsistency consistency = CheckHintConsistency(disparity, setting, attributes.sweep,
                                                             !attributes.extra_candidates.empty());
    for (const std::string& problem : consistency.problems) {
      Add(StoreHealth::kDamaged, name, fmt::format("row {}: {}", row, problem));
    }
    if (!(std::abs(consistency.coverage - index_coverage) <= kCoverageTolerance)) {
      Add(StoreHealth::kDamaged, name,
          fmt::format("row {}: the index says coverage {:.6f}, the stored hint covers {:.6f}", row,
                      index_coverage, consistency.coverage));
    }
  }

  // The lines of `split` this store must hold: all of them, or its shard's range.
  void CheckSplit(const SplitList& split, const StoreAttributes& attributes,
                  const std::optional<ShardPlacement>& shard, const RawIndex& index) {
    if (split.sha256 != attributes.split_sha256) {
      Add(StoreHealth::kSplitMismatch, "",
          fmt::format("split list {} differs from the one the store was made from ({}): SHA-256 "
                      "{} vs {}",
                      split.path, attributes.split_path, split.sha256, attributes.split_sha256));
    }
    if (shard && shard->split_rows != split.lines.size()) {
      Add(StoreHealth::kSplitMismatch, "",
          fmt::format("the store is shard {} of {} of a split of {} lines; {} has {}", shard->index,
                      shard->count, shard->split_rows, split.path, split.lines.size()));
    }
    std::vector<std::string> row_names;
    for (size_t row = 0; row < index.status.size(); ++row) row_names.push_back(RowName(index, row));
    const std::vector<SplitDifference> differences = SplitDifferences(split, row_names, shard);
    const size_t listed = std::min(differences.size(), kListedSplitDifferences);
    for (size_t k = 0; k < listed; ++k) {
      Add(StoreHealth::kSplitMismatch, differences[k].image, differences[k].message);
    }
    if (differences.size() > listed) {
      Add(StoreHealth::kSplitMismatch, "",
          fmt::format("... and {} more differences from {}", differences.size() - listed,
                      split.path));
    }
  }

  StoreVerification& result_;
  const std::string& path_;
  const VerifyProgress& progress_;
  hdf5::Handle confidence_;  // /hints/confidence, when the store keeps one
};

}  // namespace

StoreHealth StoreVerification::health() const {
  StoreHealth worst = StoreHealth::kWhole;
  for (const StoreFinding& finding : findings) worst = std::max(worst, finding.health);
  return worst;
}

StoreVerification VerifyStore(const std::string& path, const std::string& split_path,
                              const VerifyProgress& progress) {
  hdf5::DisableErrorPrinting();
  StoreVerification result;
  result.path = path;
  const bool named_partial = EndsWith(path, kPartialSuffix);
  const std::string partial_path = path + kPartialSuffix;
  const std::string journal_path =
      (named_partial ? path.substr(0, path.size() - std::strlen(kPartialSuffix)) : path) +
      kJournalSuffix;
  std::error_code error;
  const bool store_exists = fs::exists(path, error);
  const bool journal_exists = fs::exists(journal_path, error);
  if (!store_exists && !named_partial && fs::exists(partial_path, error)) {
    result.path = partial_path;
  } else if (!store_exists && !journal_exists) {
    throw StoreError(
        fmt::format("no hint store at {} (nor {}, nor {})", path, partial_path, journal_path));
  }
  result.partial = EndsWith(result.path, kPartialSuffix);
  SplitList split;
  if (!split_path.empty()) split = ReadSplitList(split_path);

  Verifier verifier(&result, progress);
  if (journal_exists) {
    const std::string message = fmt::format(
        "{} ({} bytes) holds the images of a generate of this store that did not finish: the "
        "same generate command resumes it",
        journal_path, fs::file_size(journal_path, error));
    if (store_exists && !result.partial) {
      result.notes.push_back(message);
    } else {
      verifier.Add(StoreHealth::kIncomplete, "", message);
    }
  }
  if (!store_exists && result.path == path) return result;  // only the journal is there
  if (result.partial) {
    verifier.Add(StoreHealth::kIncomplete, "",
                 fmt::format("{} is the unfinished output of generate (it is renamed to the "
                             "store's name only once every image is done)",
                             result.path));
  } else if (fs::exists(partial_path, error)) {
    result.notes.push_back(fmt::format(
        "{} exists too: a generate of this store is running or did not finish", partial_path));
  }
  try {
    verifier.CheckFile(split_path.empty() ? nullptr : &split);
  } catch (const StoreError& store_error) {
    verifier.Add(StoreHealth::kDamaged, "", store_error.WithoutPath());
  }
  return result;
}

}  // namespace depth_hints
