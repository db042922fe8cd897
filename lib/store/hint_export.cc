#include "store/hint_export.h"

#include <fmt/format.h>

#include <filesystem>
#include <stdexcept>
#include <unordered_map>

#include "dataset/input_text.h"
#include "store/npy_export.h"
#include "store/png16_export.h"

namespace depth_hints {

template <>
const Registry<ExportFormat>& RegistryOf<ExportFormat>() {
  static const Registry<ExportFormat> registry =
      MakeRegistry<ExportFormat>([](ExportFormat format) {
        switch (format) {
          case ExportFormat::kNpy:
            return NamedValue<ExportFormat>{format, "npy",
                                            "float32 (1,H,W) depth, the reference's files"};
          case ExportFormat::kPng16:
            return NamedValue<ExportFormat>{
                format, "png16",
                "KITTI disparity (uint16 = disparity x 256, 0 = no hint) and a JSON with the "
                "camera beside it"};
        }
        return NamedValue<ExportFormat>{};
      });
  return registry;
}

const char* ExportExtension(ExportFormat format) {
  switch (format) {
    case ExportFormat::kNpy:
      return ".npy";
    case ExportFormat::kPng16:
      return ".png";
  }
  return "";
}

HintExport ExportHints(const HintStoreReader& store, const std::string& out_dir,
                       ExportFormat format, bool overwrite) {
  namespace fs = std::filesystem;
  HintExport result;
  const std::string extension = ExportExtension(format);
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
                              (FrameFileStem(record.id.frame) + extension))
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
                       fmt::format("cannot create folder for exported hints: {}", error.message()));
    }
    const fs::path stem = folder / FrameFileStem(record.id.frame);
    switch (format) {
      case ExportFormat::kNpy:
        WriteNpyDepth(stem.string() + extension, store.ReadDepth(row), rule);
        break;
      case ExportFormat::kPng16:
        WriteKittiDisparityPng(stem.string() + extension, store.ReadDisparity(row), rule);
        WriteOutputFile(stem.string() + ".json", Png16Description(store.attributes(), record),
                        rule);
        break;
    }
    ++result.written;
  }
  return result;
}

}  // namespace depth_hints
