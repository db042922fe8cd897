// Writes every hint of a store as one file per image under a folder, in the reference's layout
// <out>/<sequence>/image_02|image_03/<frame:010d>.<ext>, in one of the export formats.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "store/hint_store_reader.h"
#include "util/closed_set.h"

namespace depth_hints {

enum class ExportFormat {
  kNpy,    // float32 (1,H,W) depth, 0 = no hint, byte for byte the reference's files (npy_export.h)
  kPng16,  // KITTI disparity: uint16 PNG of disparity x 256, 0 = no hint, and a JSON beside it
           // with the camera (png16_export.h)
};

// The registry (util/closed_set.h) of the names `export --format` takes: "npy", "png16".
template <>
const Registry<ExportFormat>& RegistryOf<ExportFormat>();
// ".npy", ".png".
const char* ExportExtension(ExportFormat format);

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
