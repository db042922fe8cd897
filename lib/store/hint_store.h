// What a hint store holds: one row per image of a split list or manifest, the attributes a
// reader needs to interpret the rows, and the per-image hint itself.
//
// HDF5 layout (schema 4), readable with plain h5py and the HDF5 tools, no custom filters:
//   /hints/disparity  int16 [N,H,W]  SGBM fixed point (1/16 px) in the base view; 0 = no hint
//   /hints/setting    uint8 [N,H,W]  index into the sweep of the winning setting; 255 = no hint
//   /index/...        one entry per row: sequence, frame, side, source size, coverage, status,
//                     error, the pair's calibration fx, baseline, doffs (float32; NaN = none),
//                     and (schema 3) image_path, the base image file read, relative to
//                     source_root
// Every image is resized from its source size to the store's H x W. Chunks are one image
// (1,H,W), filtered with shuffle + deflate. Root attributes: see StoreAttributes, plus
// schema_version, disparity_scale, hole_setting, hole_disparity, align_corners ("true") and
// created_utc. Schema 3 adds the root attributes hole_rule ("reference" | "never-win": see
// HoleRule) and inverse_intrinsics (how the warp's inverse intrinsics were made: see
// HintCamera::WarpInverseIntrinsics), and the index column image_path; with hole_rule
// "confidence" | "cross-check", confidence_threshold (int32). Optional (--keep-confidence):
// /hints/confidence uint8 [N,H,W], chunked and filtered as the others: 0 where there is no hint,
// else 1..255, higher = more likely right; the root attribute confidence_scale says in words how
// the value is made from the sweep (see ConfidenceScale in fusion/confidence.h). Schema 2 is schema
// 3 without them (its holes never won, its inverse was exact); schema 1 is schema 2 without the
// calibration columns. Schema 3 also has `matcher` ("opencv" | "native"; absent from
// stores made before it) and `codec` (see StoreCodec; absent: "deflate"). All are read.
// Schema 4 is schema 3 sealed (docs/store-format.md, "Integrity"): the root attribute
// attributes_sha256 (see attribute_digest.h), HDF5's Fletcher-32 filter after SZIP on an SZIP
// disparity, the numeric index columns in chunks with Fletcher-32, and the attributes
// text_sha256 and text_storage_sha256 of /index/sequence (see store_schema.h).
// ImageRecord and StoreError are plain values: safe to pass between threads.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>

#include "dataset/image_id.h"
#include "dataset/stereo_calibration.h"

namespace depth_hints {

constexpr int kStoreSchemaVersion = 4;
// The most rows a store may have (about ten times KITTI raw's images, both sides); readers refuse
// a store declaring more before they allocate anything for its index.
constexpr size_t kMaxStoreRows = 1'000'000;

constexpr int kOldestReadableSchemaVersion = 1;

// The root attributes (store_attributes.h, included only where they are read or written, so
// that a new attribute recompiles few objects).
struct StoreAttributes;

enum class ImageStatus : int8_t { kPending = 0, kDone = 1, kFailed = 2 };
// "pending", "done", "failed".
const char* StatusName(ImageStatus status);

// One row of the store index.
struct ImageRecord {
  ImageId id;            // for a line that names no image: BadLineId of its text (see image_id.h)
  int source_width = 0;  // size of the base image as read from disk
  int source_height = 0;
  float coverage = 0.f;  // share of pixels with a hint
  ImageStatus status = ImageStatus::kPending;
  std::string error;                             // why the image failed; empty otherwise
  std::optional<StereoCalibration> calibration;  // of its stereo pair; none: not calibrated
  // The base image file read (or to be read), relative to the store's source_root; empty in
  // stores before schema 3 and for a line that names no image.
  std::string image_path;
};

// An I/O or format problem with a store: the one failure lib/store throws for what is in a file
// (arguments a caller must not pass are std::invalid_argument). what() is
// "<path>: <problem>[: <hdf5_stack>]"; a message about several files names them itself and has
// no path.
class StoreError : public std::runtime_error {
 public:
  // The store file, what went wrong there, and HDF5's error stack when HDF5 reported the failure
  // ("function(): description" entries joined by "; ", outermost call first).
  StoreError(std::string path, std::string problem, std::string hdf5_stack = {})
      : std::runtime_error(path + ": " + problem + (hdf5_stack.empty() ? "" : ": " + hdf5_stack)),
        path_(std::move(path)),
        problem_(std::move(problem)),
        hdf5_stack_(std::move(hdf5_stack)) {}
  explicit StoreError(const std::string& message) : std::runtime_error(message) {}

  const std::string& path() const { return path_; }  // empty when the message names its files
  // what() without the leading "<path>: ", for reports that name the store once.
  std::string WithoutPath() const {
    return path_.empty() ? what() : problem_ + (hdf5_stack_.empty() ? "" : ": " + hdf5_stack_);
  }
  // The innermost, most specific entry of HDF5's error stack; WithoutPath() when there is none.
  std::string InnermostCause() const {
    if (hdf5_stack_.empty()) return WithoutPath();
    const size_t last = hdf5_stack_.rfind("; ");
    return last == std::string::npos ? hdf5_stack_ : hdf5_stack_.substr(last + 2);
  }

 private:
  std::string path_, problem_, hdf5_stack_;
};

}  // namespace depth_hints
