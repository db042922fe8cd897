#include "store/npy_export.h"

#include <fmt/format.h>

#include <filesystem>
#include <string_view>
#include <unordered_map>

#include "dataset/input_text.h"

static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__, ".npy export writes '<f4' from memory");

namespace depth_hints {
namespace {

// The .npy 1.0 preamble numpy 1.24 writes for a C-order float32 array of shape (1, rows, cols):
// magic, version, little-endian header length, then the header dict, which numpy follows with
// spare spaces for growing the first axis to 21 digits and pads with spaces and a newline to a
// multiple of 64 bytes in all.
std::string NpyPreamble(int rows, int cols) {
  constexpr size_t kAlignment = 64;
  constexpr size_t kGrowthAxisDigits = 21;
  constexpr char kMagic[] = "\x93NUMPY\x01\x00";
  constexpr size_t kMagicSize = sizeof(kMagic) - 1;  // without the terminating null
  const std::string first_axis = "1";
  std::string header =
      fmt::format("{{'descr': '<f4', 'fortran_order': False, 'shape': ({}, {}, {}), }}", first_axis,
                  rows, cols);
  header.append(kGrowthAxisDigits - first_axis.size(), ' ');
  const size_t unpadded = kMagicSize + 2 + header.size() + 1;
  header.append(kAlignment - unpadded % kAlignment, ' ');
  header += '\n';
  std::string preamble(kMagic, kMagicSize);
  preamble += static_cast<char>(header.size() & 0xff);
  preamble += static_cast<char>(header.size() >> 8);
  return preamble + header;
}

}  // namespace

void WriteNpyDepth(const std::string& path, const cv::Mat& depth, const OutputRule& rule) {
  if (depth.type() != CV_32FC1 || depth.dims != 2) {
    throw StoreError(path, "cannot write .npy file: depth must be a 2-D CV_32FC1 image");
  }
  OutputFile file(path, rule);
  file.Write(NpyPreamble(depth.rows, depth.cols));
  for (int y = 0; y < depth.rows; ++y) {
    file.Write(std::string_view(reinterpret_cast<const char*>(depth.ptr<float>(y)),
                                sizeof(float) * static_cast<size_t>(depth.cols)));
  }
  file.Commit();
}

NpyExport ExportNpy(const HintStoreReader& store, const std::string& out_dir, bool overwrite) {
  namespace fs = std::filesystem;
  NpyExport result;
  std::vector<size_t> done;
  std::unordered_map<std::string, size_t> row_of_file;
  for (size_t row = 0; row < store.size(); ++row) {
    const ImageRecord& record = store.record(row);
    if (record.status != ImageStatus::kDone) {
      result.without_hint.push_back(row);
      continue;
    }
    const std::string unsafe = UnsafeNameReason(record.id.sequence);
    if (!unsafe.empty() || IsBadLineId(record.id)) {
      throw StoreError(
          store.path(),
          fmt::format(
              "row {}: its sequence '{}' cannot be a folder name: {}; the store is damaged, "
              "nothing was exported",
              row, ShortText(record.id.sequence),
              unsafe.empty() ? "its frame is negative" : unsafe));
    }
    const std::string file = (fs::path(record.id.sequence) / CameraFolder(record.id.side) /
                              (FrameFileStem(record.id.frame) + ".npy"))
                                 .string();
    const auto [first, is_new] = row_of_file.emplace(file, row);
    if (!is_new) {
      throw StoreError(
          store.path(),
          fmt::format(
              "row {} lists the same image as row {} ({}); the store is damaged, nothing was "
              "exported",
              row, first->second, ShortText(ToString(record.id))));
    }
    done.push_back(row);
  }
  const std::string job = JobIdentity("export", store.path());
  ClaimOutputFolder(out_dir, job, overwrite);
  FileSet inputs;
  inputs.Add(store.path(), "the store");
  OutputRule rule;  // the folder is this job's: its files are replaced, the store never
  rule.job = job;
  rule.overwrite = true;
  rule.inputs = &inputs;
  for (const size_t row : done) {
    const ImageRecord& record = store.record(row);
    const fs::path folder = fs::path(out_dir) / record.id.sequence / CameraFolder(record.id.side);
    std::error_code error;
    fs::create_directories(folder, error);
    if (error) {
      throw StoreError(folder.string(),
                       fmt::format("cannot create folder for .npy files: {}", error.message()));
    }
    WriteNpyDepth((folder / (FrameFileStem(record.id.frame) + ".npy")).string(),
                  store.ReadDepth(row), rule);
    ++result.written;
  }
  return result;
}

}  // namespace depth_hints
