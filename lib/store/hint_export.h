// Writes every hint of a store as one file per image under a folder, in the reference's layout
// <out>/<sequence>/image_02|image_03/<frame:010d>.<ext>, in one of the export formats.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "store/hint_store_reader.h"

namespace depth_hints {

enum class ExportFormat {
  kNpy,    // float32 (1,H,W) depth, 0 = no hint, byte for byte the reference's files (npy_export.h)
  kPng16,  // KITTI disparity: uint16 PNG of disparity x 256, 0 = no hint, and a JSON beside it
           // with the camera (png16_export.h)
};

// The name `export --format` takes and the file extension of each format.
struct ExportFormatEntry {
  ExportFormat format;
  const char* name;
  const char* extension;
};
inline constexpr ExportFormatEntry kExportFormats[] = {
    {ExportFormat::kNpy, "npy", ".npy"},
    {ExportFormat::kPng16, "png16", ".png"},
};
const ExportFormatEntry& ExportFormatOf(ExportFormat format);
std::optional<ExportFormat> ParseExportFormat(const std::string& name);

struct HintExport {
  size_t written = 0;                // images written, one per done row
  std::vector<size_t> without_hint;  // the rows not done (failed or pending): nothing written
};

// Exports every row with status kDone. First checks every done row (nothing is written when one
// fails): its sequence must be a safe folder name (UnsafeNameReason), so that every file goes
// inside out_dir, and no two rows may name the same image. Then claims out_dir for this job
// ("export of <store>", its marker file: ClaimOutputFolder; another folder with files in it only
// with `overwrite`) and writes each file as a temporary renamed into place, so that a full disk
// or a kill leaves every earlier file whole. Throws StoreError naming the store, the row and the
// problem, or OutputError naming the folder or file that cannot be written.
HintExport ExportHints(const HintStoreReader& store, const std::string& out_dir,
                       ExportFormat format = ExportFormat::kNpy, bool overwrite = false);

}  // namespace depth_hints
