// The colour of a ray's hit on the synthetic street (internal to lib/synthetic): Lambertian
// shading of textures pre-filtered over the pixel's footprint.
#pragma once

#include "synthetic/ray_tracing.h"

namespace depth_hints::synthetic {

// Linear RGB (0..255) seen along o + t d at `hit`, by a camera of `focal` pixels.
Rgb Shade(const Scene& scene, const Hit& hit, const Vec3& o, const Vec3& d, float focal);

}  // namespace depth_hints::synthetic
