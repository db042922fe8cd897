#include "store/hint_store_reader.h"

#include <fmt/format.h>

#include <functional>
#include <opencv2/imgproc.hpp>
#include <unordered_map>

#include "dataset/input_text.h"
#include "store/hdf5_util.h"
#include "store/store_open.h"
#include "store/store_schema.h"

namespace depth_hints {
namespace {

struct ImageIdHash {
  size_t operator()(const ImageId& id) const {
    size_t hash = std::hash<std::string>{}(id.sequence);
    hash ^= std::hash<int>{}(id.frame) + 0x9e3779b97f4a7c15ULL + (hash << 6) + (hash >> 2);
    return hash * 2 + (id.side == Side::kRight ? 1 : 0);
  }
};

// `image` at `size` by nearest neighbour (cv::resize INTER_NEAREST); as is for an empty size.
cv::Mat ResizeNearest(const cv::Mat& image, cv::Size size) {
  if (size.empty() || size == image.size()) return image;
  cv::Mat resized;
  cv::resize(image, resized, size, 0, 0, cv::INTER_NEAREST);
  return resized;
}

// Applies `per_pixel` to every raw disparity of `disparity`, giving a CV_32FC1 image.
template <typename PerPixel>
cv::Mat MapDisparity(const cv::Mat& disparity, PerPixel per_pixel) {
  cv::Mat result(disparity.size(), CV_32FC1);
  for (int y = 0; y < disparity.rows; ++y) {
    const int16_t* in = disparity.ptr<int16_t>(y);
    float* out = result.ptr<float>(y);
    for (int x = 0; x < disparity.cols; ++x) out[x] = per_pixel(in[x]);
  }
  return result;
}

}  // namespace

const char* StatusName(ImageStatus status) {
  switch (status) {
    case ImageStatus::kPending:
      return "pending";
    case ImageStatus::kDone:
      return "done";
    case ImageStatus::kFailed:
      return "failed";
  }
  return "unknown";
}

struct HintStoreReader::Impl {
  std::string path;
  hdf5::Handle file;                            // declared first: closed last
  hdf5::Handle disparity, setting, confidence;  // confidence: invalid when the store has none
  int min_confidence = 0;
  StoreAttributes attributes;
  std::vector<ImageRecord> records;
  std::unordered_map<ImageId, size_t, ImageIdHash> rows_by_id;

  // Throws StoreError unless `row` exists and has status kDone.
  void CheckDone(size_t row) const {
    if (row >= records.size()) {
      throw StoreError(
          path, fmt::format("row {} is out of range (the store has {} rows)", row, records.size()));
    }
    const ImageRecord& record = records[row];
    if (record.status != ImageStatus::kDone) {
      throw StoreError(
          path, fmt::format("image {} (row {}) has no hint: its status is {}{}",
                            ShortText(ToString(record.id)), row, StatusName(record.status),
                            record.error.empty() ? "" : " (" + ShortText(record.error, 500) + ")"));
    }
  }

  // The raw disparity of a row with status kDone; 0 where the confidence is below the minimum.
  cv::Mat ReadRawDisparity(size_t row) const {
    CheckDone(row);
    CheckChunk(disparity, row, store_schema::kDisparityDataset);
    cv::Mat raw = ReadImage(disparity, hdf5::TypeOf<int16_t>::Memory(), CV_16SC1, row);
    if (min_confidence > 0) raw.setTo(0, ReadRawConfidence(row) < min_confidence);
    return raw;
  }

  cv::Mat ReadRawConfidence(size_t row) const {
    CheckDone(row);
    if (confidence.get() == H5I_INVALID_HID) {
      throw StoreError(
          path, "the store has no /hints/confidence (make it with generate --keep-confidence)");
    }
    CheckChunk(confidence, row, store_schema::kConfidenceDataset);
    return ReadImage(confidence, hdf5::TypeOf<uint8_t>::Memory(), CV_8UC1, row);
  }

  // Throws StoreError unless the chunk of a done row is stored (without it HDF5 would read the
  // fill value: an image without any hint).
  void CheckChunk(const hdf5::Handle& dataset, size_t row, const char* name) const {
    if (!hdf5::HasChunk(dataset.get(), row)) {
      throw StoreError(
          path,
          fmt::format(
              "damaged store: image {} (row {}) is marked done, but /hints/{} has no chunk for it "
              "(`depth-hints verify` lists all such damage)",
              ShortText(ToString(records[row].id)), row, name));
    }
  }

  // Reads image `row` of a [N, H, W] hint dataset into a new H x W image of `cv_type`.
  cv::Mat ReadImage(const hdf5::Handle& dataset, hid_t memory_type, int cv_type, size_t row) const {
    const std::string what =
        fmt::format("cannot read the hint of row {} ({})", row, ToString(records[row].id));
    cv::Mat image(attributes.camera.height, attributes.camera.width, cv_type);
    hdf5::ReadImageRow(dataset.get(), memory_type, row, image.rows, image.cols, image.data, path,
                       what);
    return image;
  }
};

HintStoreReader::HintStoreReader(const std::string& path, int min_confidence)
    : impl_(std::make_unique<Impl>()) {
  Impl& impl = *impl_;
  impl.path = path;
  OpenedStore store = OpenStore(path);
  if (min_confidence > 0 && store.confidence.get() == H5I_INVALID_HID) {
    throw StoreError(
        path,
        "a minimum confidence needs /hints/confidence, which this store has not (make it "
        "with generate --keep-confidence)");
  }
  impl.min_confidence = min_confidence;
  impl.records = store_schema::ReadIndex(store.index, store.rows, path);
  impl.attributes = std::move(store.attributes);
  impl.disparity = std::move(store.disparity);
  impl.setting = std::move(store.setting);
  impl.confidence = std::move(store.confidence);
  impl.file = std::move(store.file);
  impl.rows_by_id.reserve(store.rows);
  for (size_t row = 0; row < store.rows; ++row) impl.rows_by_id.emplace(impl.records[row].id, row);
}

HintStoreReader::~HintStoreReader() = default;

const std::string& HintStoreReader::path() const { return impl_->path; }

const StoreAttributes& HintStoreReader::attributes() const { return impl_->attributes; }
const HintCamera& HintStoreReader::camera() const { return impl_->attributes.camera; }
const SweepConfig& HintStoreReader::sweep() const { return impl_->attributes.sweep; }
const std::string& HintStoreReader::source_root() const { return impl_->attributes.source_root; }
const std::string& HintStoreReader::split_path() const { return impl_->attributes.split_path; }
const std::string& HintStoreReader::confidence_scale() const {
  return impl_->attributes.confidence_scale;
}

size_t HintStoreReader::size() const { return impl_->records.size(); }

const ImageRecord& HintStoreReader::record(size_t row) const { return impl_->records.at(row); }

std::optional<size_t> HintStoreReader::Find(const ImageId& id) const {
  const auto found = impl_->rows_by_id.find(id);
  if (found == impl_->rows_by_id.end()) return std::nullopt;
  return found->second;
}

FusedHint HintStoreReader::ReadHint(size_t row) const {
  FusedHint hint;
  hint.disparity = impl_->ReadRawDisparity(row);
  impl_->CheckChunk(impl_->setting, row, store_schema::kSettingDataset);
  hint.setting = impl_->ReadImage(impl_->setting, hdf5::TypeOf<uint8_t>::Memory(), CV_8UC1, row);
  hint.coverage = record(row).coverage;
  if (HasConfidence()) {
    hint.confidence = impl_->ReadRawConfidence(row);
    if (impl_->min_confidence > 0) {
      const cv::Mat dropped = hint.confidence < impl_->min_confidence;
      hint.setting.setTo(kHoleSetting, dropped);
      hint.confidence.setTo(0, dropped);
      hint.coverage = static_cast<double>(cv::countNonZero(hint.disparity > 0)) /
                      static_cast<double>(hint.disparity.total());
    }
  }
  return hint;
}

bool HintStoreReader::HasConfidence() const { return impl_->confidence.get() != H5I_INVALID_HID; }

cv::Mat HintStoreReader::ReadConfidence(size_t row, cv::Size size) const {
  cv::Mat confidence = impl_->ReadRawConfidence(row);
  if (impl_->min_confidence > 0) confidence.setTo(0, confidence < impl_->min_confidence);
  return ResizeNearest(confidence, size);
}

cv::Mat HintStoreReader::ReadDepth(size_t row, cv::Size size) const {
  const HintCamera& camera = impl_->attributes.camera;
  // A hole's zero has the sign the reference gives it (see kZeroDisparityHole).
  const cv::Mat depth = MapDisparity(impl_->ReadRawDisparity(row), [&camera](int16_t raw) {
    if (raw > 0) return camera.DepthFromRawDisparity(raw);
    return raw == kZeroDisparityHole ? 0.f : -0.f;
  });
  return ResizeNearest(depth, size);
}

cv::Mat HintStoreReader::ReadDisparity(size_t row, cv::Size size) const {
  const float scale = size.empty() ? 1.f
                                   : static_cast<float>(size.width) /
                                         static_cast<float>(impl_->attributes.camera.width);
  const cv::Mat disparity = MapDisparity(impl_->ReadRawDisparity(row), [scale](int16_t raw) {
    return raw > 0 ? static_cast<float>(raw) / static_cast<float>(kDisparityScale) * scale : 0.f;
  });
  return ResizeNearest(disparity, size);
}

cv::Mat HintStoreReader::ReadMetricDepth(size_t row, cv::Size size) const {
  const cv::Mat raw = impl_->ReadRawDisparity(row);
  const ImageRecord& image = record(row);
  if (!image.calibration) {
    throw StoreError(impl_->path,
                     fmt::format("image {} (row {}) has no calibration, so no metric depth",
                                 ToString(image.id), row));
  }
  const StereoCalibration& calibration = *image.calibration;
  // Raw disparity (1/16 px at the hint width) to pixels of the source image.
  const double to_source = static_cast<double>(image.source_width) /
                           (kDisparityScale * static_cast<double>(impl_->attributes.camera.width));
  const double focal_baseline = calibration.fx * calibration.baseline;
  const cv::Mat depth = MapDisparity(raw, [&](int16_t disparity) {
    const double source_disparity = disparity * to_source + calibration.doffs;
    return disparity > 0 && source_disparity > 0
               ? static_cast<float>(focal_baseline / source_disparity)
               : 0.f;
  });
  return ResizeNearest(depth, size);
}

cv::Mat HintStoreReader::ReadValidMask(size_t row, cv::Size size) const {
  return ResizeNearest(impl_->ReadRawDisparity(row) > 0, size);
}

}  // namespace depth_hints
