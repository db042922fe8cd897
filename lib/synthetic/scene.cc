#include "synthetic/scene.h"

#include <algorithm>
#include <cmath>
#include <utility>

namespace depth_hints::synthetic {
namespace {

// Extent of the street along z: from kStreetStart, cars and furniture up to kContentRange past
// the last camera, facades up to kOpenEnd before the backdrop, which is kBackdropRange past it.
constexpr float kStreetStart = -20.f;
constexpr float kContentRange = 160.f;
constexpr float kBackdropRange = 300.f;
constexpr float kOpenEnd = 40.f;

// h, s, v in [0, 1].
Rgb FromHsv(float h, float s, float v) {
  const float sector = 6.f * (h - std::floor(h));
  const int i = std::min(static_cast<int>(sector), 5);
  const float f = sector - static_cast<float>(i);
  const float p = v * (1.f - s), q = v * (1.f - s * f), t = v * (1.f - s * (1.f - f));
  const Rgb rgb[6] = {{v, t, p}, {q, v, p}, {p, v, t}, {p, q, v}, {t, p, v}, {v, p, q}};
  return 255.f * rgb[i];
}

// Hash-based generator: the same streets on every platform, unlike std:: distributions.
class Rng {
 public:
  explicit Rng(uint64_t seed) : state_(seed) {}
  uint64_t Next() {  // SplitMix64
    uint64_t z = (state_ += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  uint32_t Bits() { return static_cast<uint32_t>(Next() >> 32); }
  float Uniform(float lo, float hi) {
    return lo + (hi - lo) * static_cast<float>(Next() >> 40) * (1.f / 16777216.f);
  }
  bool Chance(float p) { return Uniform(0.f, 1.f) < p; }

 private:
  uint64_t state_;
};

void AddBox(Scene* scene, const Vec3& lo, const Vec3& hi, const Appearance& look, bool thin) {
  Primitive box;
  box.lo = lo;
  box.hi = hi;
  box.look = look;
  box.thin = thin;
  scene->primitives.push_back(box);
}

// A row of buildings along z on one side (-1 left, +1 right), their fronts at |x| >= |front|.
void AddBuildingRow(Scene* scene, Rng* rng, int side, float front, float z_begin, float z_end,
                    bool back_row) {
  float z = z_begin;
  while (z < z_end) {
    if (!back_row && rng->Chance(0.15f)) {  // an alley
      z += rng->Uniform(3.f, 8.f);
      continue;
    }
    const float length = back_row ? rng->Uniform(15.f, 50.f) : rng->Uniform(8.f, 30.f);
    const float setback = back_row ? rng->Uniform(0.f, 4.f) : rng->Uniform(0.f, 1.5f);
    const float depth = back_row ? rng->Uniform(15.f, 30.f) : kFrontRowDepth;
    const float height = back_row ? rng->Uniform(12.f, 35.f) : rng->Uniform(5.f, 22.f);
    Appearance look;
    look.material = Material::kFacade;
    look.base =
        FromHsv(rng->Uniform(0.f, 1.f), rng->Uniform(0.1f, 0.5f), rng->Uniform(0.45f, 0.85f));
    look.accent = rng->Chance(0.5f) ? FromHsv(rng->Uniform(0.05f, 0.15f), 0.1f, 0.9f)
                                    : FromHsv(rng->Uniform(0.f, 1.f), 0.3f, 0.25f);
    look.seed = rng->Bits();
    look.cell_width = rng->Uniform(2.4f, 3.6f);
    look.cell_height = rng->Uniform(2.9f, 3.6f);
    const float near_x = front + side * setback, far_x = near_x + side * depth;
    AddBox(scene, {std::min(near_x, far_x), kGroundY - height, z},
           {std::max(near_x, far_x), kGroundY, std::min(z + length, z_end)}, look, false);
    z += length;
  }
}

Rgb CarColour(Rng* rng) {
  static const Rgb kColours[] = {
      {235.f, 235.f, 232.f}, {180.f, 182.f, 186.f}, {38.f, 38.f, 42.f},
      {85.f, 88.f, 92.f},    {170.f, 32.f, 30.f},   {32.f, 62.f, 140.f},
      {30.f, 82.f, 52.f},    {200.f, 180.f, 140.f}, {220.f, 180.f, 40.f}};
  const int i = std::min(static_cast<int>(rng->Uniform(0.f, 9.f)), 8);
  return rng->Uniform(0.85f, 1.1f) * kColours[i];
}

// A car or van from z_back to z_back + length, centred on x.
void AddCar(Scene* scene, Rng* rng, float x, float z_back, float length) {
  const bool van = rng->Chance(0.15f);
  const float width = van ? rng->Uniform(1.9f, 2.1f) : rng->Uniform(1.65f, 1.9f);
  const float x0 = x - 0.5f * width, x1 = x + 0.5f * width, z1 = z_back + length;
  const float body_top = kGroundY - (van ? rng->Uniform(1.9f, 2.4f) : rng->Uniform(0.85f, 1.f));
  const Appearance paint{Material::kCarPaint, CarColour(rng), {190.f, 25.f, 25.f}, rng->Bits()};
  AddBox(scene, {x0, body_top, z_back}, {x1, kGroundY - 0.3f, z1}, paint, false);
  const Appearance tyre{Material::kTyre, Grey(30.f), Grey(160.f), rng->Bits()};
  for (const float axle : {z_back + 0.18f * length, z_back + 0.82f * length}) {
    for (const float wheel_x : {x0 + 0.02f, x1 - 0.24f}) {
      AddBox(scene, {wheel_x, kGroundY - 0.64f, axle - 0.32f},
             {wheel_x + 0.22f, kGroundY, axle + 0.32f}, tyre, false);
    }
  }
  if (van) return;
  const Appearance glass{Material::kCarGlass, {25.f, 30.f, 38.f}, paint.base, rng->Bits()};
  AddBox(scene, {x0 + 0.12f, body_top - rng->Uniform(0.45f, 0.6f), z_back + 0.22f * length},
         {x1 - 0.12f, body_top, z_back + 0.75f * length}, glass, false);
}

void AddCarRow(Scene* scene, Rng* rng, float x, float occupancy, float min_gap, float max_gap,
               float z_begin, float z_end) {
  float z = z_begin + rng->Uniform(0.f, 5.f);
  while (z < z_end) {
    if (rng->Chance(occupancy)) {
      const float length = rng->Uniform(3.8f, 4.9f);
      AddCar(scene, rng, x + rng->Uniform(-0.1f, 0.1f), z, length);
      z += length + rng->Uniform(min_gap, max_gap);
    } else {
      z += rng->Uniform(4.f, 12.f);
    }
  }
}

void AddPole(Scene* scene, float x, float z, float radius, float top, const Appearance& look) {
  Primitive pole;
  pole.shape = Shape::kPole;
  pole.lo = {x - radius, top, z - radius};
  pole.hi = {x + radius, kGroundY, z + radius};
  pole.look = look;
  pole.thin = true;
  scene->primitives.push_back(pole);
}

Appearance PoleMetal(Rng* rng) {
  return {Material::kMetal,
          FromHsv(rng->Uniform(0.5f, 0.6f), 0.1f, rng->Uniform(0.35f, 0.6f)),
          {},
          rng->Bits()};
}

// A lamp post with an arm reaching over the road (towards -side).
void AddLampPost(Scene* scene, Rng* rng, int side, float x, float z) {
  const float radius = rng->Uniform(0.06f, 0.1f);
  const float top = kGroundY - rng->Uniform(6.f, 8.5f);
  const Appearance metal = PoleMetal(rng);
  AddPole(scene, x, z, radius, top, metal);
  const float end = x - side * rng->Uniform(1.2f, 2.5f);
  AddBox(scene, {std::min(x, end), top, z - 0.05f}, {std::max(x, end), top + 0.1f, z + 0.05f},
         metal, true);
  const Appearance head{Material::kMetal, Grey(60.f), {}, rng->Bits()};
  AddBox(scene, {end - 0.3f, top + 0.1f, z - 0.18f}, {end + 0.3f, top + 0.28f, z + 0.18f}, head,
         false);
}

// A sign post with its sign facing the oncoming cameras.
void AddSignPost(Scene* scene, Rng* rng, float x, float z) {
  const float radius = rng->Uniform(0.04f, 0.07f);
  const float top = kGroundY - rng->Uniform(2.3f, 3.2f);
  AddPole(scene, x, z, radius, top, PoleMetal(rng));
  const float size = rng->Uniform(0.6f, 0.9f);
  Primitive sign;
  sign.shape = Shape::kPlate;
  sign.outline = static_cast<Outline>(std::min(static_cast<int>(rng->Uniform(0.f, 3.f)), 2));
  sign.lo = {x - 0.5f * size, top, z - radius - 0.02f};
  sign.hi = {x + 0.5f * size, top + size, z - radius - 0.02f};
  // Interior and border colours: prohibition, mandatory, warning and information signs.
  static const std::pair<Rgb, Rgb> kSchemes[] = {{{235.f, 235.f, 230.f}, {200.f, 25.f, 30.f}},
                                                 {{30.f, 70.f, 170.f}, {235.f, 235.f, 230.f}},
                                                 {{240.f, 200.f, 40.f}, {30.f, 30.f, 30.f}},
                                                 {{20.f, 120.f, 60.f}, {235.f, 235.f, 230.f}}};
  const auto& [interior, border] = kSchemes[std::min(static_cast<int>(rng->Uniform(0.f, 4.f)), 3)];
  sign.look = {Material::kSign, interior, border, rng->Bits()};
  scene->primitives.push_back(sign);
}

// A striped bollard or pole.
void AddBollard(Scene* scene, Rng* rng, float x, float z) {
  const float radius = rng->Uniform(0.05f, 0.1f);
  const float height = rng->Chance(0.5f) ? rng->Uniform(0.9f, 1.2f) : rng->Uniform(2.5f, 4.5f);
  const Rgb stripe = rng->Chance(0.5f) ? Rgb{200.f, 30.f, 30.f} : Grey(30.f);
  const Appearance look{Material::kStripedMetal, Grey(230.f), stripe, rng->Bits(), 0.f,
                        rng->Uniform(0.2f, 0.4f)};
  AddPole(scene, x, z, radius, kGroundY - height, look);
}

// Lamp posts, sign posts and bollards on the pavement of one side, near the kerb.
void AddStreetFurniture(Scene* scene, Rng* rng, int side, float kerb, float z_begin, float z_end) {
  float z = z_begin + rng->Uniform(0.f, 8.f);
  while (z < z_end) {
    const float x = kerb + side * rng->Uniform(0.35f, 0.9f);
    const float kind = rng->Uniform(0.f, 1.f);
    if (kind < 0.3f) {
      AddLampPost(scene, rng, side, x, z);
    } else if (kind < 0.7f) {
      AddSignPost(scene, rng, x, z);
    } else {
      AddBollard(scene, rng, x, z);
    }
    z += rng->Uniform(5.f, 16.f);
  }
}

}  // namespace

float OutlineInterior(const Primitive& plate, float x, float y) {
  const float nx = (x - 0.5f * (plate.lo.x + plate.hi.x)) / (0.5f * (plate.hi.x - plate.lo.x));
  const float ny = (y - 0.5f * (plate.lo.y + plate.hi.y)) / (0.5f * (plate.hi.y - plate.lo.y));
  switch (plate.outline) {
    case Outline::kDisc:
      return 1.f - std::sqrt(nx * nx + ny * ny);
    case Outline::kRectangle:
      return 1.f - std::max(std::fabs(nx), std::fabs(ny));
    case Outline::kTriangle: {
      // Apex up (y points down): corners (-1, 1), (1, 1) and (0, -1); inradius 2 / (1 + sqrt 5).
      constexpr float kInradius = 0.618034f;
      const float to_base = 1.f - ny;
      const float to_sides = (ny + 1.f - 2.f * std::fabs(nx)) / 2.236068f;
      return std::min(to_base, to_sides) / kInradius;
    }
  }
  return -1.f;
}

Scene BuildScene(const SyntheticSequenceOptions& options) {
  Rng rng(options.seed);
  Scene scene;
  const float last_z = static_cast<float>((options.num_frames - 1) * options.metres_per_frame);
  scene.backdrop_z = last_z + kBackdropRange;
  const float content_end = last_z + kContentRange;
  const float facades_end = scene.backdrop_z - kOpenEnd;

  const bool parking_right = rng.Chance(0.65f), parking_left = rng.Chance(0.5f);
  scene.road_right = kEgoLaneRight + (parking_right ? kParkingWidth : 0.f);
  scene.road_left = kOppositeLaneLeft - (parking_left ? kParkingWidth : 0.f);
  scene.slab_size = rng.Uniform(0.3f, 0.6f);
  scene.hill_height = rng.Uniform(15.f, 50.f);
  scene.ground_seed = rng.Bits();
  scene.backdrop_seed = rng.Bits();
  scene.asphalt = rng.Uniform(75.f, 105.f) * Rgb{1.f, 1.f, 1.04f};
  scene.pavement =
      FromHsv(rng.Uniform(0.02f, 0.12f), rng.Uniform(0.05f, 0.35f), rng.Uniform(0.55f, 0.75f));
  scene.kerb = Grey(rng.Uniform(145.f, 175.f));
  scene.hill_low =
      FromHsv(rng.Uniform(0.2f, 0.33f), rng.Uniform(0.4f, 0.6f), rng.Uniform(0.3f, 0.45f));
  scene.hill_high =
      FromHsv(rng.Uniform(0.07f, 0.12f), rng.Uniform(0.3f, 0.5f), rng.Uniform(0.45f, 0.6f));
  scene.sky_horizon =
      FromHsv(rng.Uniform(0.55f, 0.6f), rng.Uniform(0.1f, 0.25f), rng.Uniform(0.85f, 0.95f));
  scene.sky_zenith =
      FromHsv(rng.Uniform(0.57f, 0.62f), rng.Uniform(0.4f, 0.6f), rng.Uniform(0.7f, 0.85f));

  for (const int side : {-1, 1}) {
    const float kerb = side > 0 ? scene.road_right : scene.road_left;
    const float front = kerb + side * rng.Uniform(2.5f, 4.5f);
    AddBuildingRow(&scene, &rng, side, front, kStreetStart, facades_end, false);
    AddBuildingRow(&scene, &rng, side, front + side * kBackRowOffset, kStreetStart, facades_end,
                   true);
    AddStreetFurniture(&scene, &rng, side, kerb, kStreetStart, content_end);
  }
  if (parking_right) {
    AddCarRow(&scene, &rng, kEgoLaneRight + 0.5f * kParkingWidth, 0.7f, 0.6f, 3.f, kStreetStart,
              content_end);
  }
  if (parking_left) {
    AddCarRow(&scene, &rng, kOppositeLaneLeft - 0.5f * kParkingWidth, 0.7f, 0.6f, 3.f, kStreetStart,
              content_end);
  }
  AddCarRow(&scene, &rng, 0.5f * (kCentreLine + kOppositeLaneLeft), 0.3f, 8.f, 30.f, kStreetStart,
            content_end);
  return scene;
}

}  // namespace depth_hints::synthetic
