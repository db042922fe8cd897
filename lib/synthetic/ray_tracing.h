// Rays against the synthetic street (internal to lib/synthetic): the nearest hit among the
// primitives an image tile may see, the ground plane and the backdrop.
#pragma once

#include <vector>

#include "synthetic/scene.h"

namespace depth_hints::synthetic {

// Primitives are binned per kTileSize x kTileSize pixels.
constexpr int kTileSize = 16;

// Rays are o + t d with d.z = 1, so t is the depth along the optical axis.
constexpr int kGround = -1;
constexpr int kBackdrop = -2;
struct Hit {
  float depth = 0.f;
  int primitive = kBackdrop;  // index in Scene::primitives, kGround or kBackdrop
  int axis = 2;               // boxes: axis of the face's normal; poles: 1 on the top cap
};

// A primitive that may be hit by the rays of a tile, and the nearest depth it has there.
struct Candidate {
  float near_depth = 0.f;
  int primitive = 0;
};

// The nearest hit of the ray o + t d (d.z = 1) among the candidates (nearest first), the ground
// and the backdrop.
Hit Trace(const Scene& scene, const std::vector<Candidate>& candidates, const Vec3& o,
          const Vec3& d);

// Per image tile, the primitives whose bounds project into it, nearest first.
class TileBins {
 public:
  TileBins(const Scene& scene, const SyntheticCamera& camera, const Vec3& origin, int width,
           int height);

  const std::vector<Candidate>& At(int u, int v) const {
    return tiles_[(v / kTileSize) * columns_ + u / kTileSize];
  }

 private:
  int columns_;
  std::vector<std::vector<Candidate>> tiles_;
};

}  // namespace depth_hints::synthetic
