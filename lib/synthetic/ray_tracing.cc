#include "synthetic/ray_tracing.h"

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <utility>

namespace depth_hints::synthetic {
namespace {

constexpr float kNearDepth = 0.05f;  // nearest depth a ray can hit, metres

void IntersectBox(const Primitive& box, int index, const Vec3& o, const Vec3& inv_d, Hit* hit) {
  float t_near = kNearDepth, t_far = hit->depth;
  int axis = -1;
  for (int a = 0; a < 3; ++a) {
    float t0 = (box.lo[a] - o[a]) * inv_d[a], t1 = (box.hi[a] - o[a]) * inv_d[a];
    if (t0 > t1) std::swap(t0, t1);
    if (t0 > t_near) {
      t_near = t0;
      axis = a;
    }
    t_far = std::min(t_far, t1);
  }
  if (axis >= 0 && t_near < t_far) *hit = {t_near, index, axis};
}

void IntersectPole(const Primitive& pole, int index, const Vec3& o, const Vec3& d, Hit* hit) {
  const float radius = 0.5f * (pole.hi.x - pole.lo.x);
  const float fx = o.x - 0.5f * (pole.lo.x + pole.hi.x), fz = o.z - 0.5f * (pole.lo.z + pole.hi.z);
  const float a = d.x * d.x + 1.f;
  // The discriminant from the ray's distance to the axis, which keeps its precision far away.
  const float cross = fx - fz * d.x;
  const float discriminant = a * radius * radius - cross * cross;
  if (discriminant >= 0.f) {
    const float t = (-(fx * d.x + fz) - std::sqrt(discriminant)) / a;
    const float y = o.y + t * d.y;
    if (t > kNearDepth && t < hit->depth && y >= pole.lo.y && y <= pole.hi.y) {
      *hit = {t, index, 0};
    }
  }
  if (d.y > 0.f && o.y < pole.lo.y) {
    const float t = (pole.lo.y - o.y) / d.y;
    const float cx = fx + t * d.x, cz = fz + t;
    if (t > kNearDepth && t < hit->depth && cx * cx + cz * cz <= radius * radius) {
      *hit = {t, index, 1};
    }
  }
}

void IntersectPlate(const Primitive& plate, int index, const Vec3& o, const Vec3& d, Hit* hit) {
  const float t = plate.lo.z - o.z;
  if (t <= kNearDepth || t >= hit->depth) return;
  if (OutlineInterior(plate, o.x + t * d.x, o.y + t * d.y) >= 0.f) *hit = {t, index, 2};
}

// Image range of [a0, a1] at depths [z0, z1] (z0 > 0) along one axis.
std::pair<float, float> ProjectedRange(float a0, float a1, float z0, float z1, float focal,
                                       float centre) {
  const std::initializer_list<float> ends = {a0 / z0, a0 / z1, a1 / z0, a1 / z1};
  return {focal * std::min(ends) + centre, focal * std::max(ends) + centre};
}
int TileOf(float pixel, int size) {
  return static_cast<int>(std::clamp(pixel, 0.f, static_cast<float>(size - 1))) / kTileSize;
}

}  // namespace

Hit Trace(const Scene& scene, const std::vector<Candidate>& candidates, const Vec3& o,
          const Vec3& d) {
  Hit hit{scene.backdrop_z - o.z, kBackdrop, 2};
  if (d.y > 0.f) {
    const float t = (kGroundY - o.y) / d.y;
    if (t < hit.depth) hit = {t, kGround, 1};
  }
  const Vec3 inv_d{1.f / d.x, 1.f / d.y, 1.f};
  for (const Candidate& candidate : candidates) {
    if (candidate.near_depth >= hit.depth) break;
    const Primitive& primitive = scene.primitives[candidate.primitive];
    switch (primitive.shape) {
      case Shape::kBox:
        IntersectBox(primitive, candidate.primitive, o, inv_d, &hit);
        break;
      case Shape::kPole:
        IntersectPole(primitive, candidate.primitive, o, d, &hit);
        break;
      case Shape::kPlate:
        IntersectPlate(primitive, candidate.primitive, o, d, &hit);
        break;
    }
  }
  return hit;
}

TileBins::TileBins(const Scene& scene, const SyntheticCamera& camera, const Vec3& origin, int width,
                   int height)
    : columns_((width + kTileSize - 1) / kTileSize),
      tiles_(static_cast<size_t>(columns_) * ((height + kTileSize - 1) / kTileSize)) {
  const float focal = static_cast<float>(camera.focal);
  for (int i = 0; i < static_cast<int>(scene.primitives.size()); ++i) {
    const Primitive& p = scene.primitives[i];
    const float z0 = std::max(p.lo.z - origin.z, kNearDepth), z1 = p.hi.z - origin.z;
    if (z1 < kNearDepth) continue;
    const auto [u0, u1] = ProjectedRange(p.lo.x - origin.x, p.hi.x - origin.x, z0, z1, focal,
                                         static_cast<float>(camera.cx));
    const auto [v0, v1] = ProjectedRange(p.lo.y - origin.y, p.hi.y - origin.y, z0, z1, focal,
                                         static_cast<float>(camera.cy));
    // Rays leave up to half a pixel from the pixel centre; one pixel of margin.
    if (u1 < -1.f || v1 < -1.f || u0 > width || v0 > height) continue;
    const int c0 = TileOf(u0 - 1.f, width), c1 = TileOf(u1 + 1.f, width);
    const int r0 = TileOf(v0 - 1.f, height), r1 = TileOf(v1 + 1.f, height);
    for (int r = r0; r <= r1; ++r) {
      for (int c = c0; c <= c1; ++c) tiles_[r * columns_ + c].push_back({z0, i});
    }
  }
  for (std::vector<Candidate>& tile : tiles_) {
    std::sort(tile.begin(), tile.end(),
              [](const Candidate& a, const Candidate& b) { return a.near_depth < b.near_depth; });
  }
}

}  // namespace depth_hints::synthetic
