// Frames that are not on disk yet (a half-downloaded dataset): generate --skip-missing leaves
// their lines out of the job instead of failing them.
#pragma once

#include "dataset/stereo_manifest.h"

namespace depth_hints {

// True when the line names a pair and one of its two image files is not there at all (no entry
// by that name, not even a link): a frame not downloaded. A file that is there but unreadable,
// a bad line or bad calibration is a failure, not missing.
bool ImagesMissing(const ManifestLine& line);

}  // namespace depth_hints
