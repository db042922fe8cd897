// The fusion kernels' AVX2 + FMA copy against the baseline copy: every output float of every
// kernel, bit for bit, on random planes, rays, disparities and spans.
#include "fusion/fusion_kernels.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "dataset/hint_camera.h"
#include "dataset/image_id.h"

namespace depth_hints {
namespace {

using fusion_kernels::Kernels;
using fusion_kernels::Planes;

// Three planes of (width + 2) x (height + 2) floats (the border included) of random values in
// [0, 1], some of them multiples of 1/255 as the images' are.
struct RandomPlanes {
  RandomPlanes(int width, int height, std::mt19937& rng) : stride(width + 2) {
    std::uniform_real_distribution<float> unit(0.f, 1.f);
    std::uniform_int_distribution<int> byte(0, 255);
    for (auto& plane : data) {
      plane.resize(static_cast<size_t>(stride) * (height + 2));
      for (float& v : plane) v = byte(rng) % 2 ? static_cast<float>(byte(rng)) / 255.f : unit(rng);
    }
  }
  Planes View() const {
    return {{data[0].data() + stride + 1, data[1].data() + stride + 1, data[2].data() + stride + 1},
            stride};
  }
  std::vector<float> data[3];
  ptrdiff_t stride;
};

bool SameBits(const float* a, const float* b, size_t n) {
  return std::memcmp(a, b, n * sizeof(float)) == 0;
}

// The two copies, or a skip naming why the AVX2 one cannot run here.
#define DEPTH_HINTS_REQUIRE_AVX2_KERNELS()                                                  \
  if (!UsesAvx2Kernels(KernelIsa::kBest)) {                                                 \
    GTEST_SKIP() << "this CPU (or DEPTH_HINTS_KERNEL_ISA=baseline, or the build) gives no " \
                    "AVX2 + FMA kernels, so there is no second copy to compare";            \
  }                                                                                         \
  const Kernels& best = fusion_kernels::KernelsFor(KernelIsa::kBest);                       \
  const Kernels& baseline = fusion_kernels::KernelsFor(KernelIsa::kBaseline);               \
  ASSERT_NE(&best, &baseline)

// DEPTH_HINTS_EXPECT_KERNELS (set by the qemu test) names the copy this CPU must get.
TEST(FusionKernels, ReportsTheCopyItRuns) {
  const bool avx2 = &fusion_kernels::KernelsFor(KernelIsa::kBest) !=
                    &fusion_kernels::KernelsFor(KernelIsa::kBaseline);
  const std::string name = avx2 ? "avx2" : "baseline";
  EXPECT_EQ(name, BestKernelIsaName());
  if (const char* expected = std::getenv("DEPTH_HINTS_EXPECT_KERNELS")) {
    EXPECT_EQ(name, expected);
  }
  std::printf("fusion kernels on this CPU: %s\n", name.c_str());
}

TEST(FusionKernels, Avx2CopyGivesTheBaselineBitsOfEveryKernel) {
  DEPTH_HINTS_REQUIRE_AVX2_KERNELS();
  std::mt19937 rng(23);
  for (const auto& [width, height] : {std::pair{1, 1}, {2, 3}, {37, 5}, {203, 9}, {1024, 4}}) {
    for (Side side : {Side::kLeft, Side::kRight}) {
      SCOPED_TRACE(std::to_string(width) + "x" + std::to_string(height));
      const RandomPlanes base(width, height, rng), lookup(width, height, rng);
      const RandomPlanes warped(width, height, rng);
      const HintCamera camera = HintCamera::Reference(width, height);
      const std::array<float, 9> inv_k = camera.InverseIntrinsics();
      const float t = (side == Side::kLeft ? -1.f : 1.f) * camera.baseline;
      const fusion_kernels::WarpGeometry geometry{width,
                                                  height,
                                                  camera.fx * camera.baseline,
                                                  {camera.fx, 0.f, camera.cx, camera.fx * t, 0.f,
                                                   camera.fy, camera.cy, 0.f, 0.f, 0.f, 1.f, 0.f}};
      std::vector<float> ray_x(width), ray_y(width), ray_z(width);
      std::uniform_int_distribution<int> raw_value(-40, 16 * 200);
      std::bernoulli_distribution coin(0.5);
      std::vector<int16_t> raw(width), previous(width);
      const size_t n = width;
      for (int y = 0; y < height; ++y) {
        SCOPED_TRACE("row " + std::to_string(y));
        for (int x = 0; x < width; ++x) {
          ray_x[x] = inv_k[0] * x + inv_k[1] * y + inv_k[2];
          ray_y[x] = inv_k[3] * x + inv_k[4] * y + inv_k[5];
          ray_z[x] = inv_k[6] * x + inv_k[7] * y + inv_k[8];
          raw[x] = static_cast<int16_t>(coin(rng) ? raw_value(rng) : (coin(rng) ? 0 : -16));
          previous[x] = coin(rng) ? raw[x] : static_cast<int16_t>(raw_value(rng));
        }

        // Base statistics.
        std::vector<float> stats[2][6];
        for (int copy = 0; copy < 2; ++copy) {
          for (auto& s : stats[copy]) s.assign(n, -1.f);
          float* const mean[3] = {stats[copy][0].data(), stats[copy][1].data(),
                                  stats[copy][2].data()};
          float* const variance[3] = {stats[copy][3].data(), stats[copy][4].data(),
                                      stats[copy][5].data()};
          (copy == 0 ? best : baseline).base_statistics_row(base.View(), y, width, mean, variance);
        }
        for (int i = 0; i < 6; ++i) {
          EXPECT_TRUE(SameBits(stats[0][i].data(), stats[1][i].data(), n)) << "statistics " << i;
        }

        // The warp, with and without a previous disparity (untouched pixels keep their value).
        const int16_t* const previous_rows[2] = {nullptr, previous.data()};
        for (const int16_t* prev : previous_rows) {
          std::vector<float> samples[2][2], out[2][3];
          for (int copy = 0; copy < 2; ++copy) {
            for (auto& s : samples[copy]) s.assign(n, 0.f);
            for (auto& o : out[copy]) o.assign(n, std::numeric_limits<float>::quiet_NaN());
            float* const rows[3] = {out[copy][0].data(), out[copy][1].data(), out[copy][2].data()};
            (copy == 0 ? best : baseline)
                .warp_row(geometry, lookup.View(), raw.data(), prev, ray_x.data(), ray_y.data(),
                          ray_z.data(), samples[copy][0].data(), samples[copy][1].data(), rows);
          }
          for (int i = 0; i < 2; ++i) {
            EXPECT_TRUE(SameBits(samples[0][i].data(), samples[1][i].data(), n)) << "sample " << i;
          }
          for (int c = 0; c < 3; ++c) {
            EXPECT_TRUE(SameBits(out[0][c].data(), out[1][c].data(), n)) << "warp channel " << c;
          }
        }

        // The loss over a random span, against the random statistics of row y.
        std::uniform_int_distribution<int> column(0, width);
        int begin = column(rng), end = column(rng);
        if (begin > end) std::swap(begin, end);
        std::vector<float> loss[2], scratch(6 * n);
        const float* const mean[3] = {stats[1][0].data(), stats[1][1].data(), stats[1][2].data()};
        const float* const variance[3] = {stats[1][3].data(), stats[1][4].data(),
                                          stats[1][5].data()};
        for (int copy = 0; copy < 2; ++copy) {
          loss[copy].assign(n, -1.f);
          (copy == 0 ? best : baseline)
              .loss_row(warped.View(), base.View(), mean, variance, y, begin, end, width,
                        scratch.data(), loss[copy].data());
        }
        EXPECT_TRUE(SameBits(loss[0].data(), loss[1].data(), n)) << "loss " << begin << ".." << end;

        // The argmin step with the runner-up, from a random earlier state.
        std::uniform_real_distribution<float> value(0.f, 1.f);
        std::vector<float> best_loss(n), other(n);
        std::vector<uint8_t> index(n);
        std::vector<int16_t> winner(n);
        for (size_t x = 0; x < n; ++x) {
          best_loss[x] = coin(rng) ? value(rng) : std::numeric_limits<float>::infinity();
          other[x] = coin(rng) ? value(rng) : std::numeric_limits<float>::infinity();
          index[x] = static_cast<uint8_t>(x % 7);
          winner[x] = coin(rng) ? raw[x] : std::numeric_limits<int16_t>::min();
        }
        for (const auto& [holes_compete, tracked] :
             {std::pair{true, true}, {false, true}, {true, false}, {false, false}}) {
          std::vector<float> b[2] = {best_loss, best_loss}, o[2] = {other, other};
          std::vector<float> h[2] = {other, other};
          std::vector<uint8_t> i[2] = {index, index};
          std::vector<int16_t> w[2] = {winner, winner};
          for (int copy = 0; copy < 2; ++copy) {  // without runner-up and hole loss, or with both
            (copy == 0 ? best : baseline)
                .score_row(raw.data(), loss[1].data(), begin, end, holes_compete, 5, b[copy].data(),
                           i[copy].data(), tracked ? w[copy].data() : nullptr,
                           tracked ? o[copy].data() : nullptr, tracked ? h[copy].data() : nullptr);
          }
          EXPECT_TRUE(SameBits(b[0].data(), b[1].data(), n));
          EXPECT_TRUE(SameBits(o[0].data(), o[1].data(), n));
          EXPECT_TRUE(SameBits(h[0].data(), h[1].data(), n));
          EXPECT_EQ(i[0], i[1]);
          EXPECT_EQ(w[0], w[1]);
        }
        // The agreement count of this row's disparities against another candidate's.
        std::vector<uint8_t> agreement[2] = {index, index};
        std::vector<int16_t> shifted(raw);
        for (size_t x = 0; x < n; ++x) shifted[x] = static_cast<int16_t>(raw[x] + (x % 5) * 8 - 16);
        for (int copy = 0; copy < 2; ++copy) {
          (copy == 0 ? best : baseline)
              .agreement_row(shifted.data(), raw.data(), width, agreement[copy].data());
        }
        EXPECT_EQ(agreement[0], agreement[1]);

        // The hint's row from the winners (index 7 and 255: no candidate won), and the image as
        // floats.
        const int16_t* const rows[3] = {raw.data(), shifted.data(), previous.data()};
        const uint8_t settings[3] = {4, 0, 9};
        std::vector<uint8_t> winners(n);
        for (size_t x = 0; x < n; ++x) winners[x] = x % 11 == 0 ? 255 : static_cast<uint8_t>(x % 4);
        std::vector<int16_t> disparity[2] = {raw, raw};
        std::vector<uint8_t> setting[2] = {index, index};
        int hints[2] = {};
        for (int copy = 0; copy < 2; ++copy) {
          hints[copy] = (copy == 0 ? best : baseline)
                            .hint_row(rows, settings, 3, winners.data(), width, 255, -1,
                                      disparity[copy].data(), setting[copy].data());
        }
        EXPECT_EQ(disparity[0], disparity[1]);
        EXPECT_EQ(setting[0], setting[1]);
        EXPECT_EQ(hints[0], hints[1]);
        std::vector<uint8_t> rgb(3 * n);
        for (size_t k = 0; k < rgb.size(); ++k) rgb[k] = static_cast<uint8_t>(rng());
        std::vector<float> unit[2][3];
        for (int copy = 0; copy < 2; ++copy) {
          for (auto& plane : unit[copy]) plane.assign(n, -1.f);
          float* const out[3] = {unit[copy][0].data(), unit[copy][1].data(), unit[copy][2].data()};
          (copy == 0 ? best : baseline).unit_row(rgb.data(), width, out);
        }
        for (int c = 0; c < 3; ++c) {
          EXPECT_TRUE(SameBits(unit[0][c].data(), unit[1][c].data(), n)) << "unit channel " << c;
        }
      }
    }
  }
}

}  // namespace
}  // namespace depth_hints
