// The synthetic street as a list of textured primitives (internal to lib/synthetic): its types,
// its cross-section and BuildScene, a deterministic function of the options' seed and length.
// A built Scene is only read afterwards: safe to share between threads.
#pragma once

#include <cstdint>
#include <vector>

#include "synthetic/synthetic_sequence.h"

namespace depth_hints::synthetic {

constexpr float kGroundY = static_cast<float>(kSyntheticCameraHeight);
// Street cross-section, x in metres: the cameras' lane [kCentreLine, kEgoLaneRight], the opposite
// lane [kOppositeLaneLeft, kCentreLine], parking strips outside them on some streets, then
// pavements, a row of facades and a taller row kBackRowOffset behind it.
constexpr float kEgoLaneRight = 2.f;
constexpr float kCentreLine = -1.5f;
constexpr float kOppositeLaneLeft = -5.f;
constexpr float kParkingWidth = 2.3f;
constexpr float kKerbWidth = 0.3f;
constexpr float kFrontRowDepth = 12.f;
constexpr float kBackRowOffset = 14.f;

struct Vec3 {
  float x = 0.f, y = 0.f, z = 0.f;
  float operator[](int axis) const { return axis == 0 ? x : (axis == 1 ? y : z); }
};
inline Vec3 operator+(const Vec3& a, const Vec3& b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
inline Vec3 operator*(float s, const Vec3& a) { return {s * a.x, s * a.y, s * a.z}; }
inline float Dot(const Vec3& a, const Vec3& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }

// Linear RGB, 0..255.
struct Rgb {
  float r = 0.f, g = 0.f, b = 0.f;
};
inline Rgb operator+(const Rgb& a, const Rgb& b) { return {a.r + b.r, a.g + b.g, a.b + b.b}; }
inline Rgb operator*(float s, const Rgb& a) { return {s * a.r, s * a.g, s * a.b}; }
inline Rgb Mix(const Rgb& a, const Rgb& b, float t) { return (1.f - t) * a + t * b; }
inline Rgb Grey(float value) { return {value, value, value}; }

enum class Shape {
  kBox,
  kPole,   // vertical cylinder inscribed in the box's x-z extent
  kPlate,  // zero thickness in the plane z = lo.z, facing -z, its outline inside the box
};
enum class Outline { kRectangle, kDisc, kTriangle };
enum class Material { kFacade, kCarPaint, kCarGlass, kTyre, kMetal, kStripedMetal, kSign };

struct Appearance {
  Material material = Material::kMetal;
  Rgb base;
  Rgb accent;  // window frames, tail lights, wheel rims, roof, stripes or sign border
  uint32_t seed = 0;
  float cell_width = 0.f;   // facades: window spacing
  float cell_height = 0.f;  // facades: storey height; striped metal: stripe period
};

struct Primitive {
  Shape shape = Shape::kBox;
  Outline outline = Outline::kRectangle;
  Vec3 lo, hi;  // axis-aligned bounds
  Appearance look;
  bool thin = false;  // counted in the thin-structure mask
};

struct Scene {
  std::vector<Primitive> primitives;
  float backdrop_z = 0.f;
  float road_left = 0.f, road_right = 0.f;  // kerb lines
  float slab_size = 0.5f;                   // pavement slabs
  float hill_height = 30.f;
  uint32_t ground_seed = 0, backdrop_seed = 0;
  Rgb asphalt, pavement, kerb, hill_low, hill_high, sky_horizon, sky_zenith;
};

// Distance of (x, y) from a plate's outline inwards, in units of half the plate's size, scaled
// to 1 at the centre of the outline's inscribed circle; negative outside.
float OutlineInterior(const Primitive& plate, float x, float y);

Scene BuildScene(const SyntheticSequenceOptions& options);

}  // namespace depth_hints::synthetic
