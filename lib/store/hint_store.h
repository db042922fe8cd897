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
// the value is made from the sweep (see ConfidenceScale in fusion.h). Schema 2 is schema 3
// without them (its holes never won, its inverse was exact); schema 1 is schema 2 without the
// calibration columns. Schema 3 also has `matcher` ("opencv" | "native"; absent from
// stores made before it) and `codec` (see StoreCodec; absent: "deflate"). All are read.
// Schema 4 is schema 3 sealed (docs/store-format.md, "Integrity"): the root attribute
// attributes_sha256 (see attribute_digest.h), HDF5's Fletcher-32 filter after SZIP on an SZIP
// disparity, the numeric index columns in chunks with Fletcher-32, and the attributes
// text_sha256 and text_storage_sha256 of /index/sequence (see store_schema.h).
#pragma once

#include <cstdint>
#include <opencv2/core.hpp>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>

#include "dataset/hint_camera.h"
#include "dataset/image_id.h"
#include "dataset/stereo_calibration.h"
#include "fusion/fusion.h"
#include "stereo/sweep_config.h"

namespace depth_hints {

constexpr int kStoreSchemaVersion = 4;
// The most rows a store may have (about ten times KITTI raw's images, both sides); readers refuse
// a store declaring more before they allocate anything for its index.
constexpr size_t kMaxStoreRows = 1'000'000;

// How the hint chunks are compressed, root attribute `codec`. Readers need not care: HDF5
// decodes both with its built-in filters.
enum class StoreCodec {
  kDeflate,  // every dataset shuffle + deflate: read by every HDF5 and h5py build
  // /hints/disparity with HDF5's SZIP filter (libaec; nearest-neighbour coding, 8 pixels per
  // block); the uint8 maps shuffle + deflate, which compresses them better. Needs an HDF5 built
  // with SZIP to read.
  kSzip,
};

inline const char* StoreCodecName(StoreCodec codec) {
  return codec == StoreCodec::kSzip ? "szip" : "deflate";
}
inline std::optional<StoreCodec> ParseStoreCodec(const std::string& name) {
  if (name == "deflate") return StoreCodec::kDeflate;
  if (name == "szip") return StoreCodec::kSzip;
  return std::nullopt;
}
constexpr int kOldestReadableSchemaVersion = 1;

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

// Root attributes: what a reader needs, and what is needed to reproduce the store.
struct StoreAttributes {
  HintCamera camera;  // hint resolution, normalised intrinsics, baseline
  SweepConfig sweep;
  std::string tool_version;
  std::string source_root;   // the KITTI root (layout root, manifest folder) of the images
  std::string split_path;    // the split list or manifest; for a layout, what was scanned
  std::string split_sha256;  // hex SHA-256 of its bytes (of a layout: of the listing found)
  // Schema 3; what a schema 1 or 2 store was made with: holes never won, exact inverse.
  HolePolicy holes{HoleRule::kNeverWin};     // as RecordedHolePolicy gives it
  std::string inverse_intrinsics = "exact";  // HintCamera::WarpInverseIntrinsicsName()
  // What a /hints/confidence value means (ConfidenceScale); empty: the store has no confidence.
  std::string confidence_scale;
  // generate --cross-check's tolerance in pixels (root attribute cross_check_pixels, float32);
  // 0: no cross-check (the attribute is absent).
  float cross_check_pixels = 0;
  // The matcher that made the disparities, "opencv" or "native" (same bits; schema 3; stores of
  // schema 1 and 2 were all made by OpenCV and read as "opencv").
  std::string matcher = "opencv";
  StoreCodec codec = StoreCodec::kDeflate;
  // generate --extra-candidates: the folder of the extra candidate maps (root attribute
  // `extra_candidates`; absent: none); a pixel it wins has setting index sweep.settings.size().
  std::string extra_candidates;
  // generate --no-sweep: the extra candidate was the only one (root attribute
  // `extra_candidates_only` "true"; absent: false); the sweep attributes then say what was not run.
  bool extra_candidates_only = false;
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
