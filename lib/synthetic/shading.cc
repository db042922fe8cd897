#include "synthetic/shading.h"

#include <algorithm>
#include <cmath>

#include "synthetic/noise.h"

namespace depth_hints::synthetic {
namespace {

// Grazing surfaces count as this steep when their texture is filtered.
constexpr float kMinCosine = 0.1f;

const Vec3 kSun{0.36f, -0.83f, -0.42f};  // unit vector towards the light

float Lambert(const Vec3& normal) { return 0.55f + 0.45f * std::max(0.f, Dot(normal, kSun)); }

// Where a ray meets a primitive: the outward normal and coordinates along the surface (metres;
// t is the height above the ground on vertical faces).
struct Surface {
  Vec3 normal;
  float s = 0.f, t = 0.f;
};

Surface SurfaceAt(const Primitive& primitive, const Hit& hit, const Vec3& p, const Vec3& d) {
  const float height = kGroundY - p.y;
  const Vec3& lo = primitive.lo;
  switch (primitive.shape) {
    case Shape::kBox:
      if (hit.axis == 0) return {{d.x > 0.f ? -1.f : 1.f, 0.f, 0.f}, p.z - lo.z, height};
      if (hit.axis == 1) return {{0.f, d.y > 0.f ? -1.f : 1.f, 0.f}, p.x - lo.x, p.z - lo.z};
      return {{0.f, 0.f, -1.f}, p.x - lo.x, height};
    case Shape::kPole: {
      if (hit.axis == 1) return {{0.f, -1.f, 0.f}, p.x - lo.x, p.z - lo.z};
      const float radius = 0.5f * (primitive.hi.x - lo.x);
      const float nx = (p.x - lo.x - radius) / radius, nz = (p.z - lo.z - radius) / radius;
      return {{nx, 0.f, nz}, radius * std::atan2(nz, nx), height};
    }
    case Shape::kPlate:
      return {{0.f, 0.f, -1.f}, p.x - lo.x, height};
  }
  return {};
}

Rgb ShadeFacade(const Appearance& look, const Surface& surface, float footprint) {
  const float s = surface.s, t = surface.t;
  const float grime = Fbm(s, t, look.seed, 3.f, footprint, 8);
  Rgb colour = (0.95f + 1.1f * grime) * look.base;
  // Cornices between storeys, and vertical stains.
  colour = Mix(colour, look.accent, 0.8f * Bands(t, look.cell_height, -0.1f, 0.2f, footprint));
  const float streaks = Fbm(4.f * s, 0.25f * t, look.seed + 11, 2.f, 4.f * footprint, 4);
  colour = (1.f + 0.5f * streaks) * colour;
  if (surface.normal.x == 0.f) return colour;  // side walls have no windows
  const float cw = look.cell_width, ch = look.cell_height;
  const float frame = Bands(s, cw, 0.22f * cw, 0.56f * cw, footprint) *
                      Bands(t, ch, 0.3f * ch, 0.52f * ch, footprint);
  const float glass = Bands(s, cw, 0.26f * cw, 0.48f * cw, footprint) *
                      Bands(t, ch, 0.34f * ch, 0.44f * ch, footprint);
  // Reflections, and each window's blind drawn to its own height.
  const float reflection =
      std::clamp(0.4f + 1.6f * Fbm(s, t, look.seed + 5, 4.f, footprint, 6), 0.f, 1.f);
  const float blind_fade = std::clamp(1.5f - footprint / cw, 0.f, 1.f);
  const float window_top = ch * (std::floor(t / ch) + 0.78f);
  const float blind = blind_fade *
                      LatticeValue(static_cast<int>(std::floor(s / cw)),
                                   static_cast<int>(std::floor(t / ch)), look.seed + 9) *
                      Coverage(t, window_top - 0.4f * ch, window_top, footprint);
  Rgb pane = Mix({22.f, 28.f, 40.f}, {150.f, 170.f, 190.f}, reflection);
  pane = Mix(pane, {205.f, 195.f, 170.f}, blind);
  colour = Mix(colour, look.accent, frame);
  return Mix(colour, pane, glass);
}

Rgb ShadeCarPaint(const Primitive& car, const Surface& surface, float footprint) {
  const Appearance& look = car.look;
  const float s = surface.s, t = surface.t;
  Rgb colour = (0.9f + 0.7f * Fbm(s, t, look.seed, 1.5f, footprint, 6)) * look.base;
  const float bottom = kGroundY - car.hi.y, height = car.hi.y - car.lo.y;
  const Rgb trim = Grey(35.f);
  colour =
      Mix(colour, trim, Coverage(t, bottom + 0.35f * height, bottom + 0.43f * height, footprint));
  if (surface.normal.z != 0.f) {
    const float width = car.hi.x - car.lo.x;
    const float lights = (Coverage(s, 0.05f * width, 0.25f * width, footprint) +
                          Coverage(s, 0.75f * width, 0.95f * width, footprint)) *
                         Coverage(t, bottom + 0.6f * height, bottom + 0.85f * height, footprint);
    colour = Mix(colour, look.accent, lights);
    const float plate_bottom = bottom + 0.12f * height;
    const float plate = Coverage(s, 0.5f * width - 0.26f, 0.5f * width + 0.26f, footprint) *
                        Coverage(t, plate_bottom, plate_bottom + 0.12f, footprint);
    const float characters = plate * Bands(s, 0.065f, 0.01f, 0.03f, footprint) *
                             Coverage(t, plate_bottom + 0.025f, plate_bottom + 0.095f, footprint);
    colour = Mix(colour, {235.f, 235.f, 225.f}, plate);
    colour = Mix(colour, Grey(20.f), characters);
  } else if (surface.normal.x != 0.f) {
    const float length = car.hi.z - car.lo.z;
    const float seams = Coverage(s, 0.3f * length, 0.3f * length + 0.02f, footprint) +
                        Coverage(s, 0.56f * length, 0.56f * length + 0.02f, footprint);
    const float handles = (Coverage(s, 0.36f * length, 0.36f * length + 0.15f, footprint) +
                           Coverage(s, 0.62f * length, 0.62f * length + 0.15f, footprint)) *
                          Coverage(t, bottom + 0.7f * height, bottom + 0.76f * height, footprint);
    colour = Mix(colour, trim, std::min(1.f, seams + handles));
  }
  return colour;
}

Rgb ShadeCarGlass(const Primitive& cabin, const Surface& surface, float footprint) {
  const Appearance& look = cabin.look;
  if (surface.normal.y != 0.f) {
    return (0.9f + 0.6f * Fbm(surface.s, surface.t, look.seed, 1.f, footprint, 5)) * look.accent;
  }
  const float reflection = std::clamp(
      0.35f + 1.6f * Fbm(surface.s, surface.t, look.seed + 1, 1.2f, footprint, 6), 0.f, 1.f);
  const Rgb glass = Mix(look.base, {150.f, 165.f, 185.f}, reflection);
  // Pillars in the body colour at the ends of the windows.
  const float span = surface.normal.x != 0.f ? cabin.hi.z - cabin.lo.z : cabin.hi.x - cabin.lo.x;
  const float pillars = 1.f - Coverage(surface.s, 0.1f, span - 0.1f, footprint);
  return Mix(glass, look.accent, pillars);
}

Rgb ShadeTyre(const Primitive& wheel, const Surface& surface, float footprint) {
  const Appearance& look = wheel.look;
  const Rgb rubber =
      (1.f + 0.9f * Fbm(surface.s, surface.t, look.seed, 0.3f, footprint, 4)) * look.base;
  if (surface.normal.x == 0.f) return rubber;
  const float rs = surface.s - 0.5f * (wheel.hi.z - wheel.lo.z);
  const float rt = surface.t - 0.5f * (wheel.hi.y - wheel.lo.y);
  const float rim = std::clamp((0.2f - std::sqrt(rs * rs + rt * rt)) / footprint + 0.5f, 0.f, 1.f);
  const Rgb metal =
      (0.8f + 0.8f * Fbm(surface.s, surface.t, look.seed + 1, 0.15f, footprint, 3)) * look.accent;
  return Mix(rubber, metal, rim);
}

Rgb ShadeMetal(const Appearance& look, const Surface& surface, float footprint) {
  Rgb colour = look.base;
  if (look.material == Material::kStripedMetal) {
    colour = Mix(look.base, look.accent,
                 Bands(surface.t, look.cell_height, 0.f, 0.5f * look.cell_height, footprint));
  }
  return (0.85f + 1.f * Fbm(surface.s, surface.t, look.seed, 0.8f, footprint, 6)) * colour;
}

Rgb ShadeSign(const Primitive& sign, const Vec3& p, float footprint) {
  const Appearance& look = sign.look;
  const float inner = OutlineInterior(sign, p.x, p.y);
  const float edge = footprint / (0.5f * (sign.hi.x - sign.lo.x));
  const float border = std::clamp((0.25f - inner) / edge + 0.5f, 0.f, 1.f);
  const float rim = std::clamp((0.06f - inner) / edge + 0.5f, 0.f, 1.f);
  Rgb colour = Mix(look.base, look.accent, border);
  colour = Mix(colour, Grey(200.f), rim);
  // A pictogram: dark blots in the middle.
  const float glyph = std::clamp(6.f * Fbm(p.x, p.y, look.seed, 0.3f, footprint, 4), 0.f, 1.f) *
                      std::clamp((inner - 0.42f) / edge + 0.5f, 0.f, 1.f);
  colour = Mix(colour, Grey(25.f), glyph);
  return (0.9f + 0.5f * Fbm(p.x, p.y, look.seed + 1, 0.5f, footprint, 4)) * colour;
}

Rgb ShadeGround(const Scene& scene, float x, float z, float footprint) {
  const uint32_t seed = scene.ground_seed;
  if (x > scene.road_left && x < scene.road_right) {
    const float grain = Fbm(x, z, seed, 3.f, footprint, 9);
    const float repairs = std::clamp(4.f * Fbm(x, z, seed + 1, 14.f, footprint, 3), 0.f, 1.f);
    const Rgb asphalt = (1.f - 0.3f * repairs + 1.3f * grain) * scene.asphalt;
    const float dashes = Bands(z, 9.f, 0.f, 3.f, footprint);
    const float paint = std::min(
        1.f, Coverage(x, kEgoLaneRight - 0.2f, kEgoLaneRight - 0.08f, footprint) +
                 Coverage(x, kOppositeLaneLeft + 0.08f, kOppositeLaneLeft + 0.2f, footprint) +
                 dashes * Coverage(x, kCentreLine - 0.06f, kCentreLine + 0.06f, footprint));
    const float wear = std::clamp(0.8f + 2.f * Fbm(x, z, seed + 2, 0.6f, footprint, 4), 0.f, 1.f);
    return Mix(asphalt, {225.f, 225.f, 215.f}, paint * wear);
  }
  if (x > scene.road_left - kKerbWidth && x < scene.road_right + kKerbWidth) {
    const Rgb granite = (1.f + 1.f * Fbm(x, z, seed + 3, 0.4f, footprint, 5)) * scene.kerb;
    return Mix(granite, 0.4f * scene.kerb, Bands(z, 1.f, -0.01f, 0.02f, footprint));
  }
  const float slab = scene.slab_size;
  const float tint_fade = std::clamp(2.f - 2.f * footprint / slab, 0.f, 1.f);
  const float tint = tint_fade * (LatticeValue(static_cast<int>(std::floor(x / slab)),
                                               static_cast<int>(std::floor(z / slab)), seed + 4) -
                                  0.5f);
  const float noise = Fbm(x, z, seed + 5, 2.f, footprint, 8);
  const Rgb pavement = (1.f + 0.4f * tint + 1.2f * noise) * scene.pavement;
  const float joints =
      std::max(Bands(x, slab, -0.01f, 0.02f, footprint), Bands(z, slab, -0.01f, 0.02f, footprint));
  return Mix(pavement, 0.45f * scene.pavement, joints);
}

// The backdrop plane: hills against a cloudy sky; x and height above the ground in metres.
Rgb ShadeBackdrop(const Scene& scene, float x, float height, float footprint) {
  const uint32_t seed = scene.backdrop_seed;
  const float ridge = scene.hill_height * (0.6f + 0.8f * Fbm(x, 0.f, seed, 160.f, footprint, 6));
  const float hill = std::clamp((ridge - height) / footprint + 0.5f, 0.f, 1.f);
  const float vegetation =
      std::clamp(0.5f + 1.8f * Fbm(x, height, seed + 1, 30.f, footprint, 9), 0.f, 1.f);
  const Rgb hills = Mix(scene.hill_low, scene.hill_high, vegetation);
  const Rgb sky = Mix(scene.sky_horizon, scene.sky_zenith, std::clamp(height / 150.f, 0.f, 1.f));
  const float haze = Fbm(x, height, seed + 3, 8.f, footprint, 6);
  const float cloud = Fbm(x, 2.5f * height, seed + 2, 90.f, footprint, 9);
  const float cloudiness = std::clamp(2.5f * cloud + 0.6f, 0.f, 1.f);
  const Rgb clouds =
      Mix((1.f + 0.15f * haze) * sky, Grey(245.f - 120.f * std::max(0.f, cloud)), cloudiness);
  return Mix(clouds, hills, hill);
}

}  // namespace

Rgb Shade(const Scene& scene, const Hit& hit, const Vec3& o, const Vec3& d, float focal) {
  const Vec3 p = o + hit.depth * d;
  const float pixel = hit.depth / focal;  // metres per pixel facing the camera
  if (hit.primitive == kBackdrop) return ShadeBackdrop(scene, p.x, kGroundY - p.y, pixel);
  const float inv_length = 1.f / std::sqrt(Dot(d, d));
  if (hit.primitive == kGround) {
    const Vec3 up{0.f, -1.f, 0.f};
    // Ground points along an image row share their depth in both views, so the texture may be
    // undersampled along the row's normal without breaking stereo: the footprint is the geometric
    // mean of the pixel's two extents on the ground.
    const float footprint = pixel / std::sqrt(std::max(d.y * inv_length, kMinCosine));
    return Lambert(up) * ShadeGround(scene, p.x, p.z, footprint);
  }
  const Primitive& primitive = scene.primitives[hit.primitive];
  const Surface surface = SurfaceAt(primitive, hit, p, d);
  const float cosine = std::fabs(Dot(surface.normal, d)) * inv_length;
  const float footprint = pixel / std::max(cosine, kMinCosine);
  Rgb colour;
  switch (primitive.look.material) {
    case Material::kFacade:
      colour = ShadeFacade(primitive.look, surface, footprint);
      break;
    case Material::kCarPaint:
      colour = ShadeCarPaint(primitive, surface, footprint);
      break;
    case Material::kCarGlass:
      colour = ShadeCarGlass(primitive, surface, footprint);
      break;
    case Material::kTyre:
      colour = ShadeTyre(primitive, surface, footprint);
      break;
    case Material::kMetal:
    case Material::kStripedMetal:
      colour = ShadeMetal(primitive.look, surface, footprint);
      break;
    case Material::kSign:
      colour = ShadeSign(primitive, p, footprint);
      break;
  }
  // Ambient occlusion near the ground.
  const float contact = 0.7f + 0.3f * std::min(1.f, (kGroundY - p.y) / 0.6f);
  return contact * Lambert(surface.normal) * colour;
}

}  // namespace depth_hints::synthetic
