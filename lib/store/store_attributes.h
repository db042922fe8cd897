// The root attributes of a hint store (hint_store.h): what a reader needs to interpret its rows,
// and what is needed to reproduce it. A plain value: safe to share between threads once built.
#pragma once

#include <string>

#include "dataset/hint_camera.h"
#include "fusion/fusion_options.h"
#include "stereo/sweep_config.h"
#include "store/store_codec.h"

namespace depth_hints {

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

}  // namespace depth_hints
