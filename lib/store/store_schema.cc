#include "store/store_schema.h"

#include <fmt/format.h>

#include <cmath>
#include <ctime>
#include <iterator>
#include <limits>

#include "dataset/input_text.h"
#include "dataset/split_list.h"
#include "image/image_io.h"
#include "store/store_attributes.h"

namespace depth_hints::store_schema {
namespace {

struct CameraFloat {
  const char* name;
  float HintCamera::*member;
};
constexpr CameraFloat kCameraFloats[] = {{"fx", &HintCamera::fx},
                                         {"fy", &HintCamera::fy},
                                         {"cx", &HintCamera::cx},
                                         {"cy", &HintCamera::cy},
                                         {"baseline", &HintCamera::baseline}};

struct SgbmInt {
  const char* name;
  int SgbmCommonParams::*member;
};
constexpr SgbmInt kSgbmInts[] = {
    {"sgbm_min_disparity", &SgbmCommonParams::min_disparity},
    {"sgbm_p1", &SgbmCommonParams::p1},
    {"sgbm_p2", &SgbmCommonParams::p2},
    {"sgbm_disp12_max_diff", &SgbmCommonParams::disp12_max_diff},
    {"sgbm_pre_filter_cap", &SgbmCommonParams::pre_filter_cap},
    {"sgbm_uniqueness_ratio", &SgbmCommonParams::uniqueness_ratio},
    {"sgbm_speckle_window_size", &SgbmCommonParams::speckle_window_size},
    {"sgbm_speckle_range", &SgbmCommonParams::speckle_range}};

struct TextField {
  const char* name;
  std::string StoreAttributes::*member;
};
constexpr TextField kTextFields[] = {{"tool_version", &StoreAttributes::tool_version},
                                     {"source_root", &StoreAttributes::source_root},
                                     {"split_path", &StoreAttributes::split_path},
                                     {"split_sha256", &StoreAttributes::split_sha256}};

// Constants of the schema, written for readers of the file and checked when it is opened.
struct SchemaConstant {
  const char* name;
  int32_t value;
};
constexpr SchemaConstant kSchemaConstants[] = {{"disparity_scale", kDisparityScale},
                                               {"hole_setting", kHoleSetting},
                                               {"hole_disparity", kHoleDisparity}};

constexpr char kSchemaVersion[] = "schema_version";
constexpr char kHoleRule[] = "hole_rule";
constexpr char kInverseIntrinsics[] = "inverse_intrinsics";
constexpr char kConfidenceThreshold[] = "confidence_threshold";
constexpr char kCrossCheckPixels[] = "cross_check_pixels";
constexpr char kConfidenceScale[] = "confidence_scale";
constexpr char kExtraCandidates[] = "extra_candidates";
constexpr char kExtraCandidatesOnly[] = "extra_candidates_only";

// The calibration columns of schema 2: where a record keeps each value, where the index keeps
// each dataset.
struct CalibrationColumn {
  const char* name;
  double StereoCalibration::*value;
  hdf5::Handle IndexDatasets::*dataset;
};
constexpr CalibrationColumn kCalibrationColumns[] = {
    {"fx", &StereoCalibration::fx, &IndexDatasets::fx},
    {"baseline", &StereoCalibration::baseline, &IndexDatasets::baseline},
    {"doffs", &StereoCalibration::doffs, &IndexDatasets::doffs}};

std::string UtcNow() {
  const std::time_t now = std::time(nullptr);
  std::tm utc{};
  gmtime_r(&now, &utc);
  char text[32];
  std::strftime(text, sizeof(text), "%Y-%m-%dT%H:%M:%SZ", &utc);
  return text;
}

// How an index column is stored: a number of one exact file type, a variable-length string, or
// the one-byte fixed string of `side`.
struct ColumnType {
  hid_t number = H5I_INVALID_HID;  // H5T_STD_..., H5T_IEEE_...; invalid for strings
  bool fixed_one_byte_string = false;
  const char* name;  // as the schema says it
};
constexpr ColumnType kText{H5I_INVALID_HID, false, "str"};
constexpr ColumnType kSideLetter{H5I_INVALID_HID, true, "one-byte string"};
ColumnType Number(hid_t type, const char* name) { return {type, false, name}; }

bool HasType(hid_t dataset, const ColumnType& expected, const std::string& path) {
  const hdf5::Handle type(H5Dget_type(dataset), H5Tclose, path, "cannot inspect the index");
  if (expected.number != H5I_INVALID_HID) return H5Tequal(type.get(), expected.number) > 0;
  if (H5Tget_class(type.get()) != H5T_STRING) return false;
  if (expected.fixed_one_byte_string) {
    return H5Tis_variable_str(type.get()) == 0 && H5Tget_size(type.get()) == 1;
  }
  return H5Tis_variable_str(type.get()) > 0;
}

hdf5::Handle OpenColumn(hid_t index_group, const char* name, const ColumnType& type, size_t rows,
                        const std::string& path) {
  hdf5::Handle dataset = hdf5::OpenDataset(index_group, name, path);
  const std::vector<hsize_t> shape = hdf5::DatasetShape(dataset.get(), path);
  if (shape.size() != 1 || shape[0] != rows) {
    throw StoreError(path, fmt::format("not a hint store: /{}/{} does not hold {} rows",
                                       kIndexGroup, name, rows));
  }
  if (!HasType(dataset.get(), type, path)) {
    throw StoreError(path, fmt::format("bad hint store: /{}/{} is not of type {}, as the schema "
                                       "says (readers do not convert it)",
                                       kIndexGroup, name, type.name));
  }
  hdf5::CheckStorage(dataset.get(), rows, path, name);
  return dataset;
}

template <typename T>
std::vector<T> ReadNumbers(const hdf5::Handle& dataset, size_t rows, const std::string& path) {
  std::vector<T> values(rows);
  hdf5::ReadColumn(dataset.get(), hdf5::TypeOf<T>::Memory(), values.data(), path);
  return values;
}

// Every store's camera is the reference's at its hint size (generate makes no other).
void CheckCamera(const HintCamera& camera, const std::string& path) {
  if (!WithinImageLimits(camera.width, camera.height)) {
    throw StoreError(
        path,
        fmt::format(
            "bad hint store: its hint size {}x{} is beyond any image this tool makes (at most {} "
            "px a side, {} px in all)",
            camera.width, camera.height, kMaxImageSide, kMaxImagePixels));
  }
  const HintCamera reference = HintCamera::Reference(camera.width, camera.height);
  for (const CameraFloat& field : kCameraFloats) {
    const float stored = camera.*field.member, expected = reference.*field.member;
    // Relative 1e-6: float32 rounding of other ways to compute it, far below any damage.
    if (!(std::abs(stored - expected) <= 1e-6f * expected)) {
      throw StoreError(path,
                       fmt::format("bad hint store: its camera {} is {}, but a store of {}x{} "
                                   "hints has {} (the reference camera)",
                                   field.name, stored, camera.width, camera.height, expected));
    }
  }
}

std::string IndexTextSha256(const std::vector<std::string>& sequence,
                            const std::vector<std::string>& image_path) {
  std::string bytes;
  for (const std::vector<std::string>* column : {&sequence, &image_path}) {
    for (const std::string& text : *column) {
      bytes += text;
      bytes += '\0';
    }
  }
  return Sha256Hex(bytes);
}

std::string IndexStorageSha256(const IndexDatasets& index, const std::string& path) {
  std::string bytes;
  for (const hdf5::Handle* column : {&index.sequence, &index.error, &index.image_path}) {
    if (column->get() != H5I_INVALID_HID) bytes += hdf5::ContiguousBytes(column->get(), path);
  }
  return Sha256Hex(bytes);
}

// The hole policy, the one place a store writes and reads it: hole_rule, and the parameters
// its rule uses (confidence_threshold for "confidence").
void WriteHolePolicy(hid_t file, const HolePolicy& policy, const std::string& path) {
  hdf5::WriteAttribute(file, kHoleRule, std::string(NameOf(policy.rule)), path);
  if (NeedsConfidence(policy.rule)) {
    hdf5::WriteAttribute(file, kConfidenceThreshold, int32_t{policy.min_confidence}, path);
  }
}

HolePolicy ReadHolePolicy(hid_t file, const std::string& path) {
  const std::string rule = hdf5::ReadStringAttribute(file, kHoleRule, path);
  const std::optional<HoleRule> hole_rule = ValueNamed<HoleRule>(rule);
  if (!hole_rule) {
    throw StoreError(path, fmt::format("bad hint store: unknown {} '{}'", kHoleRule, rule));
  }
  HolePolicy policy{*hole_rule};
  if (NeedsConfidence(policy.rule)) {
    policy.min_confidence = hdf5::ReadIntAttribute(file, kConfidenceThreshold, path);
  }
  return policy;
}

}  // namespace

void WriteAttributes(hid_t file, const StoreAttributes& attributes, const std::string& path) {
  hdf5::WriteAttribute(file, kSchemaVersion, int32_t{kStoreSchemaVersion}, path);
  hdf5::WriteAttribute(file, "width", int32_t{attributes.camera.width}, path);
  hdf5::WriteAttribute(file, "height", int32_t{attributes.camera.height}, path);
  for (const CameraFloat& field : kCameraFloats) {
    hdf5::WriteAttribute(file, field.name, attributes.camera.*field.member, path);
  }
  for (const SchemaConstant& constant : kSchemaConstants) {
    hdf5::WriteAttribute(file, constant.name, constant.value, path);
  }
  std::vector<int32_t> block_sizes, num_disparities;
  for (const SweepSetting& setting : attributes.sweep.settings) {
    block_sizes.push_back(setting.block_size);
    num_disparities.push_back(setting.num_disparities);
  }
  hdf5::WriteAttribute(file, "sweep_block_size", block_sizes, path);
  hdf5::WriteAttribute(file, "sweep_num_disparities", num_disparities, path);
  for (const SgbmInt& field : kSgbmInts) {
    hdf5::WriteAttribute(file, field.name, int32_t{attributes.sweep.common.*field.member}, path);
  }
  for (const TextField& field : kTextFields) {
    hdf5::WriteAttribute(file, field.name, attributes.*field.member, path);
  }
  hdf5::WriteAttribute(file, "matcher", attributes.matcher, path);
  hdf5::WriteAttribute(file, "codec", std::string(NameOf(attributes.codec)), path);
  hdf5::WriteAttribute(file, "align_corners", std::string("true"), path);
  WriteHolePolicy(file, attributes.holes, path);
  hdf5::WriteAttribute(file, kInverseIntrinsics, attributes.inverse_intrinsics, path);
  if (!attributes.confidence_scale.empty()) {
    hdf5::WriteAttribute(file, kConfidenceScale, attributes.confidence_scale, path);
  }
  if (attributes.cross_check_pixels > 0) {
    hdf5::WriteAttribute(file, kCrossCheckPixels, attributes.cross_check_pixels, path);
  }
  if (!attributes.extra_candidates.empty()) {
    hdf5::WriteAttribute(file, kExtraCandidates, attributes.extra_candidates, path);
  }
  if (attributes.extra_candidates_only) {
    hdf5::WriteAttribute(file, kExtraCandidatesOnly, std::string("true"), path);
  }
  hdf5::WriteAttribute(file, "created_utc", UtcNow(), path);
}

int32_t ReadSchemaVersion(hid_t file, const std::string& path) {
  if (!hdf5::HasAttribute(file, kSchemaVersion, path)) {
    throw StoreError(
        path, fmt::format("not a hint store: the file has no '{}' attribute", kSchemaVersion));
  }
  const int32_t version = hdf5::ReadIntAttribute(file, kSchemaVersion, path);
  if (version < kOldestReadableSchemaVersion || version > kStoreSchemaVersion) {
    throw StoreError(
        path, fmt::format("unsupported hint store schema_version {} (this build reads {} to {})",
                          version, kOldestReadableSchemaVersion, kStoreSchemaVersion));
  }
  return version;
}

StoreAttributes ReadAttributes(hid_t file, const std::string& path) {
  const int32_t version = ReadSchemaVersion(file, path);
  for (const SchemaConstant& constant : kSchemaConstants) {
    const int32_t value = hdf5::ReadIntAttribute(file, constant.name, path);
    if (value != constant.value) {
      throw StoreError(
          path, fmt::format("bad hint store: {} is {}, schema {} has {}", constant.name, value,
                            kStoreSchemaVersion, constant.value));
    }
  }
  StoreAttributes attributes;
  attributes.camera.width = hdf5::ReadIntAttribute(file, "width", path);
  attributes.camera.height = hdf5::ReadIntAttribute(file, "height", path);
  for (const CameraFloat& field : kCameraFloats) {
    attributes.camera.*field.member = hdf5::ReadFloatAttribute(file, field.name, path);
  }
  CheckCamera(attributes.camera, path);
  const std::vector<int32_t> block_sizes =
      hdf5::ReadIntArrayAttribute(file, "sweep_block_size", path);
  const std::vector<int32_t> num_disparities =
      hdf5::ReadIntArrayAttribute(file, "sweep_num_disparities", path);
  if (block_sizes.size() != num_disparities.size()) {
    throw StoreError(
        path,
        fmt::format("bad hint store: sweep_block_size has {} entries, sweep_num_disparities {}",
                    block_sizes.size(), num_disparities.size()));
  }
  for (size_t k = 0; k < block_sizes.size(); ++k) {
    attributes.sweep.settings.push_back({block_sizes[k], num_disparities[k]});
  }
  for (const SgbmInt& field : kSgbmInts) {
    attributes.sweep.common.*field.member = hdf5::ReadIntAttribute(file, field.name, path);
  }
  for (const TextField& field : kTextFields) {
    attributes.*field.member = hdf5::ReadStringAttribute(file, field.name, path);
  }
  if (version >= 3) {
    attributes.holes = ReadHolePolicy(file, path);
    attributes.inverse_intrinsics = hdf5::ReadStringAttribute(file, kInverseIntrinsics, path);
    if (hdf5::HasAttribute(file, kConfidenceScale, path)) {
      attributes.confidence_scale = hdf5::ReadStringAttribute(file, kConfidenceScale, path);
    }
    if (hdf5::HasAttribute(file, kCrossCheckPixels, path)) {
      attributes.cross_check_pixels = hdf5::ReadFloatAttribute(file, kCrossCheckPixels, path);
    }
  }
  if (hdf5::HasAttribute(file, "matcher", path)) {
    attributes.matcher = hdf5::ReadStringAttribute(file, "matcher", path);
  }
  if (hdf5::HasAttribute(file, kExtraCandidates, path)) {
    attributes.extra_candidates = hdf5::ReadStringAttribute(file, kExtraCandidates, path);
  }
  if (hdf5::HasAttribute(file, kExtraCandidatesOnly, path)) {
    attributes.extra_candidates_only =
        hdf5::ReadStringAttribute(file, kExtraCandidatesOnly, path) == "true";
  }
  if (hdf5::HasAttribute(file, "codec", path)) {
    const std::string name = hdf5::ReadStringAttribute(file, "codec", path);
    const std::optional<StoreCodec> codec = ValueNamed<StoreCodec>(name);
    if (!codec) throw StoreError(fmt::format("{}: bad hint store: unknown codec '{}'", path, name));
    attributes.codec = *codec;
  }
  return attributes;
}

IndexDatasets CreateIndex(hid_t index_group, size_t rows, const std::string& path) {
  const hdf5::Handle text = hdf5::Utf8StringType(path);
  const hdf5::Handle side = hdf5::FixedStringType(1, path);
  const auto column = [&](const char* name, hid_t file_type) {
    return hdf5::CreateColumn(index_group, name, file_type, rows, path);
  };
  return {column("sequence", text.get()),
          column("frame", hdf5::TypeOf<int32_t>::File()),
          column("side", side.get()),
          column("source_width", hdf5::TypeOf<int32_t>::File()),
          column("source_height", hdf5::TypeOf<int32_t>::File()),
          column("coverage", hdf5::TypeOf<float>::File()),
          column("status", hdf5::TypeOf<int8_t>::File()),
          column("error", text.get()),
          column("fx", hdf5::TypeOf<float>::File()),
          column("baseline", hdf5::TypeOf<float>::File()),
          column("doffs", hdf5::TypeOf<float>::File()),
          column("image_path", text.get())};
}

IndexDatasets OpenIndex(hid_t index_group, size_t rows, const std::string& path) {
  const auto column = [&](const char* name, const ColumnType& type) {
    return OpenColumn(index_group, name, type, rows, path);
  };
  // A column newer than schema 1 (calibration) or 2 (image_path): absent from older stores.
  const auto optional_column = [&](const char* name, const ColumnType& type) {
    const htri_t exists = H5Lexists(index_group, name, H5P_DEFAULT);
    if (exists < 0) hdf5::Fail(path, fmt::format("cannot look for /{}/{}", kIndexGroup, name));
    return exists > 0 ? column(name, type) : hdf5::Handle();
  };
  const ColumnType int32 = Number(hdf5::TypeOf<int32_t>::File(), "int32");
  const ColumnType float32 = Number(hdf5::TypeOf<float>::File(), "float32");
  return {column("sequence", kText),
          column("frame", int32),
          column("side", kSideLetter),
          column("source_width", int32),
          column("source_height", int32),
          column("coverage", float32),
          column("status", Number(hdf5::TypeOf<int8_t>::File(), "int8")),
          column("error", kText),
          optional_column("fx", float32),
          optional_column("baseline", float32),
          optional_column("doffs", float32),
          optional_column("image_path", kText)};
}

void WriteIndexCalibration(const IndexDatasets& index, size_t first, const ImageRecord* records,
                           size_t count, const std::string& path) {
  for (const CalibrationColumn& calibration : kCalibrationColumns) {
    std::vector<float> values(count, std::numeric_limits<float>::quiet_NaN());
    for (size_t i = 0; i < count; ++i) {
      if (records[i].calibration) {
        values[i] = static_cast<float>(*records[i].calibration.*calibration.value);
      }
    }
    hdf5::WriteColumnRows((index.*calibration.dataset).get(), hdf5::TypeOf<float>::Memory(), first,
                          count, values.data(), path);
  }
}

void WriteIndexIds(const IndexDatasets& index, size_t first, const ImageRecord* records,
                   size_t count, const std::string& path) {
  std::vector<std::string> sequence_text(count), image_path_text(count);  // the columns are UTF-8
  std::vector<const char*> sequence(count), image_path(count);
  std::vector<int32_t> frame(count);
  std::vector<char> side(count);
  for (size_t i = 0; i < count; ++i) {
    sequence_text[i] = EscapeText(records[i].id.sequence);
    sequence[i] = sequence_text[i].c_str();
    image_path_text[i] = EscapeText(records[i].image_path);
    image_path[i] = image_path_text[i].c_str();
    frame[i] = records[i].id.frame;
    side[i] = SideLetter(records[i].id.side);
  }
  const hdf5::Handle text = hdf5::Utf8StringType(path);
  const hdf5::Handle side_type = hdf5::FixedStringType(1, path);
  hdf5::WriteColumnRows(index.sequence.get(), text.get(), first, count, sequence.data(), path);
  hdf5::WriteColumnRows(index.frame.get(), hdf5::TypeOf<int32_t>::Memory(), first, count,
                        frame.data(), path);
  hdf5::WriteColumnRows(index.side.get(), side_type.get(), first, count, side.data(), path);
  hdf5::WriteColumnRows(index.image_path.get(), text.get(), first, count, image_path.data(), path);
}

void WriteIndexOutcomes(const IndexDatasets& index, size_t first, const ImageRecord* records,
                        size_t count, bool with_error, const std::string& path) {
  std::vector<int32_t> source_width(count), source_height(count);
  std::vector<float> coverage(count);
  std::vector<int8_t> status(count);
  std::vector<std::string> error_text(count);
  std::vector<const char*> error(count);
  for (size_t i = 0; i < count; ++i) {
    const ImageRecord& record = records[i];
    source_width[i] = record.source_width;
    source_height[i] = record.source_height;
    coverage[i] = record.coverage;
    status[i] = static_cast<int8_t>(record.status);
    if (with_error) error_text[i] = EscapeText(record.error);  // the column is UTF-8
    error[i] = error_text[i].c_str();
  }
  const auto write = [&](const hdf5::Handle& dataset, hid_t memory_type, const void* data) {
    hdf5::WriteColumnRows(dataset.get(), memory_type, first, count, data, path);
  };
  write(index.source_width, hdf5::TypeOf<int32_t>::Memory(), source_width.data());
  write(index.source_height, hdf5::TypeOf<int32_t>::Memory(), source_height.data());
  write(index.coverage, hdf5::TypeOf<float>::Memory(), coverage.data());
  if (with_error) write(index.error, hdf5::Utf8StringType(path).get(), error.data());
  // Last, so that a row is only marked done or failed once the rest of its entry is stored.
  write(index.status, hdf5::TypeOf<int8_t>::Memory(), status.data());
}

void SealIndexStorage(hid_t file, const IndexDatasets& index, const std::string& path) {
  hdf5::Check(H5Fflush(file, H5F_SCOPE_LOCAL), path, "cannot flush the hint store");
  hdf5::WriteAttribute(index.sequence.get(), kIndexStorageDigest, IndexStorageSha256(index, path),
                       path);
}

void CheckIndexStorage(const IndexDatasets& index, const std::string& path) {
  if (!hdf5::HasAttribute(index.sequence.get(), kIndexStorageDigest, path)) {
    if (!index.sealed) return;
    throw StoreError(path, fmt::format("damaged store: /{}/sequence has lost its attribute '{}' "
                                       "(every complete store of this schema has it)",
                                       kIndexGroup, kIndexStorageDigest));
  }
  const std::string stored =
      hdf5::ReadStringAttribute(index.sequence.get(), kIndexStorageDigest, path);
  std::string computed;
  try {
    computed = IndexStorageSha256(index, path);
  } catch (const StoreError&) {
    computed.clear();  // a column moved elsewhere: not as written
  }
  if (stored != computed) {
    throw StoreError(path, fmt::format("damaged store: the string columns of /{} are not stored "
                                       "as they were written (their SHA-256 '{}' differs: the "
                                       "file is damaged, or was rewritten by a tool such as "
                                       "h5repack)",
                                       kIndexGroup, kIndexStorageDigest));
  }
}

void SealIndexText(const IndexDatasets& index, const std::string& path) {
  hdf5::WriteAttribute(index.sequence.get(), kIndexTextDigest,
                       IndexTextSha256(hdf5::ReadStringColumn(index.sequence.get(), path),
                                       hdf5::ReadStringColumn(index.image_path.get(), path)),
                       path);
}

void CheckIndexText(const IndexDatasets& index, const std::vector<std::string>& sequence,
                    const std::vector<std::string>& image_path, const std::string& path) {
  if (!hdf5::HasAttribute(index.sequence.get(), kIndexTextDigest, path)) {
    if (!index.sealed) return;
    throw StoreError(path, fmt::format("damaged store: /{}/sequence has lost its attribute '{}' "
                                       "(every store of this schema has it)",
                                       kIndexGroup, kIndexTextDigest));
  }
  if (hdf5::ReadStringAttribute(index.sequence.get(), kIndexTextDigest, path) !=
      IndexTextSha256(sequence, image_path)) {
    throw StoreError(path, fmt::format("damaged store: the sequences or image paths of /{} do not "
                                       "match their SHA-256 '{}'",
                                       kIndexGroup, kIndexTextDigest));
  }
}

std::vector<ImageRecord> ReadIndex(const IndexDatasets& index, size_t rows,
                                   const std::string& path) {
  CheckIndexStorage(index, path);
  const std::vector<std::string> sequence = hdf5::ReadStringColumn(index.sequence.get(), path);
  const std::vector<std::string> error = hdf5::ReadStringColumn(index.error.get(), path);
  const bool has_image_path = index.image_path.get() != H5I_INVALID_HID;
  const std::vector<std::string> image_path =
      has_image_path ? hdf5::ReadStringColumn(index.image_path.get(), path)
                     : std::vector<std::string>();
  CheckIndexText(index, sequence, image_path, path);
  const std::vector<int32_t> frame = ReadNumbers<int32_t>(index.frame, rows, path);
  const std::vector<int32_t> source_width = ReadNumbers<int32_t>(index.source_width, rows, path);
  const std::vector<int32_t> source_height = ReadNumbers<int32_t>(index.source_height, rows, path);
  const std::vector<float> coverage = ReadNumbers<float>(index.coverage, rows, path);
  const std::vector<int8_t> status = ReadNumbers<int8_t>(index.status, rows, path);
  std::vector<char> side(rows);
  const hdf5::Handle side_type = hdf5::FixedStringType(1, path);
  hdf5::ReadColumn(index.side.get(), side_type.get(), side.data(), path);
  std::vector<std::vector<float>> calibration;  // per column; none for a schema 1 store
  for (const CalibrationColumn& column : kCalibrationColumns) {
    const hdf5::Handle& dataset = index.*column.dataset;
    if (dataset.get() != H5I_INVALID_HID) {
      calibration.push_back(ReadNumbers<float>(dataset, rows, path));
    }
  }

  std::vector<ImageRecord> records(rows);
  for (size_t row = 0; row < rows; ++row) {
    if (side[row] != 'l' && side[row] != 'r') {
      throw StoreError(path, fmt::format("bad hint store: row {} has side '{}'", row,
                                         std::string(1, side[row])));
    }
    if (status[row] < 0 || status[row] > static_cast<int8_t>(ImageStatus::kFailed)) {
      throw StoreError(path, fmt::format("bad hint store: row {} has status {}", row, status[row]));
    }
    ImageRecord& record = records[row];
    record.id.sequence = sequence[row];
    record.id.frame = frame[row];
    record.id.side = side[row] == 'l' ? Side::kLeft : Side::kRight;
    record.source_width = source_width[row];
    record.source_height = source_height[row];
    record.coverage = coverage[row];
    record.status = static_cast<ImageStatus>(status[row]);
    record.error = error[row];
    if (has_image_path) record.image_path = image_path[row];
    if (calibration.size() == std::size(kCalibrationColumns) &&
        !(std::isnan(calibration[0][row]) && std::isnan(calibration[1][row]) &&
          std::isnan(calibration[2][row]))) {
      StereoCalibration& stereo = record.calibration.emplace();
      for (size_t k = 0; k < calibration.size(); ++k) {
        stereo.*kCalibrationColumns[k].value = calibration[k][row];
      }
      if (const std::string problem = CalibrationProblem(stereo); !problem.empty()) {
        throw StoreError(path, fmt::format("bad hint store: row {} has a calibration that cannot "
                                           "be used (fx {}, baseline {}, doffs {}): {}",
                                           row, stereo.fx, stereo.baseline, stereo.doffs, problem));
      }
    }
  }
  return records;
}

}  // namespace depth_hints::store_schema
