// Writes a store out in the reference's layout so that its Python trainer reads our hints:
// <out>/<sequence>/image_02|image_03/<frame:010d>.npy, float32 (1,H,W) depth, 0 = no hint.
#pragma once

#include <string>
#include <vector>

#include "store/hint_store_reader.h"
#include "util/output_file.h"

namespace depth_hints {

// Writes one float32 array of shape (1, rows, cols) as a .npy (format 1.0, byte for byte as numpy
// writes it) under the output rule. Throws StoreError (bad array) or OutputError naming the file.
void WriteNpyDepth(const std::string& path, const cv::Mat& depth, const OutputRule& rule = {});

struct NpyExport {
  size_t written = 0;                // .npy files written, one per done row
  std::vector<size_t> without_hint;  // the rows not done (failed or pending): nothing written
};

// Exports every row with status kDone. First checks every done row (nothing is written when one
// fails): its sequence must be a safe folder name (UnsafeNameReason), so that every file goes
// inside out_dir, and no two rows may name the same image. Then claims out_dir for this job
// ("export of <store>", its marker file: ClaimOutputFolder; another folder with files in it only
// with `overwrite`) and writes each file as a temporary renamed into place, so that a full disk
// or a kill leaves every earlier file whole. Throws StoreError naming the store, the row and the
// problem, or OutputError naming the folder or file that cannot be written.
NpyExport ExportNpy(const HintStoreReader& store, const std::string& out_dir,
                    bool overwrite = false);

}  // namespace depth_hints
