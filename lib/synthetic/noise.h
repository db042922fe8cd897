// Procedural noise for the synthetic street's textures: integer hashes, lattice and fractal value
// noise, and the share of a pixel footprint inside stripes. Deterministic on every platform.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace depth_hints::synthetic {

inline uint32_t Hash(uint32_t x) {
  x ^= x >> 16;
  x *= 0x7FEB352Du;
  x ^= x >> 15;
  x *= 0x846CA68Bu;
  x ^= x >> 16;
  return x;
}

inline float UnitFloat(uint32_t h) { return static_cast<float>(h >> 8) * (1.f / 16777216.f); }

// A value in [0, 1) per integer lattice point.
inline float LatticeValue(int x, int y, uint32_t seed) {
  return UnitFloat(Hash(static_cast<uint32_t>(x) ^ Hash(static_cast<uint32_t>(y) ^ seed)));
}

// Smoothly interpolated lattice values, in [0, 1].
inline float ValueNoise(float x, float y, uint32_t seed) {
  const float fx = std::floor(x), fy = std::floor(y);
  const int ix = static_cast<int>(fx), iy = static_cast<int>(fy);
  float tx = x - fx, ty = y - fy;
  tx = tx * tx * (3.f - 2.f * tx);
  ty = ty * ty * (3.f - 2.f * ty);
  const uint32_t row0 = Hash(static_cast<uint32_t>(iy) ^ seed);
  const uint32_t row1 = Hash(static_cast<uint32_t>(iy + 1) ^ seed);
  const uint32_t col0 = static_cast<uint32_t>(ix), col1 = static_cast<uint32_t>(ix + 1);
  const float v00 = UnitFloat(Hash(col0 ^ row0)), v10 = UnitFloat(Hash(col1 ^ row0));
  const float v01 = UnitFloat(Hash(col0 ^ row1)), v11 = UnitFloat(Hash(col1 ^ row1));
  const float top = v00 + tx * (v10 - v00), bottom = v01 + tx * (v11 - v01);
  return top + ty * (bottom - top);
}

constexpr float kFbmGain = 2.f;

// Fractal value noise with zero mean, clamped to [-1, 1], standard deviation about 0.4: `octaves`
// octaves from `wavelength` (metres) down, each rotated, at half the wavelength and 0.8 the
// amplitude of the one before. An octave fades out as its wavelength falls from three to two
// footprints (metres per pixel), below which a pixel centre cannot sample it.
inline float Fbm(float x, float y, uint32_t seed, float wavelength, float footprint, int octaves) {
  float sum = 0.f, total = 0.f, amplitude = 1.f;
  float u = x / wavelength, v = y / wavelength;
  for (int i = 0; i < octaves; ++i) {
    total += amplitude;
    const float fade = std::clamp(wavelength / footprint - 2.f, 0.f, 1.f);
    if (fade > 0.f) {
      sum +=
          amplitude * fade * (2.f * ValueNoise(u, v, Hash(seed + static_cast<uint32_t>(i))) - 1.f);
    }
    const float rotated_u = 1.6f * u - 1.2f * v + 17.3f;
    v = 1.2f * u + 1.6f * v + 5.9f;
    u = rotated_u;
    wavelength *= 0.5f;
    amplitude *= 0.8f;
  }
  return std::clamp(kFbmGain * sum / total, -1.f, 1.f);
}

// Share of a footprint centred at x inside [x0, x1].
inline float Coverage(float x, float x0, float x1, float footprint) {
  const float overlap = std::min(x1, x + 0.5f * footprint) - std::max(x0, x - 0.5f * footprint);
  return std::clamp(overlap / footprint, 0.f, 1.f);
}

// Share of a footprint centred at x inside the bands [start + k period, start + k period + width]
// (width < period); their mean share once the footprint nears the period.
inline float Bands(float x, float period, float start, float width, float footprint) {
  const float mean = width / period;
  if (footprint >= period) return mean;
  const float local = x - start - period * std::floor((x - start) / period);
  const float exact = Coverage(local, -period, width - period, footprint) +
                      Coverage(local, 0.f, width, footprint) +
                      Coverage(local, period, width + period, footprint);
  const float blend = std::clamp(2.f * footprint / period - 1.f, 0.f, 1.f);
  return exact + (mean - exact) * blend;
}

}  // namespace depth_hints::synthetic
