#include "synthetic/render.h"

#include <fmt/format.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <stdexcept>
#include <vector>

#include "synthetic/ray_tracing.h"
#include "synthetic/shading.h"

namespace depth_hints::synthetic {
namespace {

uint8_t Quantise(float value) { return static_cast<uint8_t>(std::clamp(value, 0.f, 255.f) + 0.5f); }

// Geometry is supersampled and texture pre-filtered (by footprint): the samples of a pixel are
// grouped by the surface they hit, and each group is shaded once, weighted by its share, at the
// pixel centre if the centre ray hits that surface, else at its sample nearest the centre.
SyntheticView RenderView(const Scene& scene, const SyntheticCamera& camera, const Vec3& origin,
                         const SyntheticSequenceOptions& options) {
  const int width = options.width, height = options.height, n = options.supersampling;
  const TileBins bins(scene, camera, origin, width, height);
  const float focal = static_cast<float>(camera.focal), inv_focal = 1.f / focal;
  const float cx = static_cast<float>(camera.cx), cy = static_cast<float>(camera.cy);
  const float focal_baseline = static_cast<float>(camera.focal * camera.baseline);
  const float sample_weight = 1.f / static_cast<float>(n * n);
  SyntheticView view;
  view.image.create(height, width, CV_8UC3);
  view.disparity.create(height, width, CV_32FC1);
  view.thin_mask.create(height, width, CV_8UC1);
  struct Group {
    Hit hit;  // the hit that is shaded
    Vec3 ray;
    float offset = 0.f;  // squared distance of its ray from the pixel centre, pixels
    int samples = 0;
  };
  tbb::parallel_for(tbb::blocked_range<int>(0, height), [&](const tbb::blocked_range<int>& rows) {
    std::vector<Group> groups;
    for (int v = rows.begin(); v != rows.end(); ++v) {
      auto* image = view.image.ptr<cv::Vec3b>(v);
      auto* disparity = view.disparity.ptr<float>(v);
      auto* mask = view.thin_mask.ptr<uint8_t>(v);
      for (int u = 0; u < width; ++u) {
        const std::vector<Candidate>& candidates = bins.At(u, v);
        const Vec3 centre_ray{(u - cx) * inv_focal, (v - cy) * inv_focal, 1.f};
        const Hit centre = Trace(scene, candidates, origin, centre_ray);
        disparity[u] = focal_baseline / centre.depth;
        mask[u] = centre.primitive >= 0 && scene.primitives[centre.primitive].thin ? 255 : 0;
        groups.assign(1, {centre, centre_ray, 0.f, 0});
        for (int j = 0; j < n; ++j) {
          for (int i = 0; i < n; ++i) {
            const float du = (i + 0.5f) / n - 0.5f, dv = (j + 0.5f) / n - 0.5f;
            const Vec3 ray{(u + du - cx) * inv_focal, (v + dv - cy) * inv_focal, 1.f};
            const Hit hit = Trace(scene, candidates, origin, ray);
            const float offset = du * du + dv * dv;
            auto group = std::find_if(groups.begin(), groups.end(), [&](const Group& g) {
              return g.hit.primitive == hit.primitive && g.hit.axis == hit.axis;
            });
            if (group == groups.end()) {
              groups.push_back({hit, ray, offset, 0});
              group = groups.end() - 1;
            } else if (offset < group->offset) {
              *group = {hit, ray, offset, group->samples};
            }
            ++group->samples;
          }
        }
        Rgb colour;
        for (const Group& group : groups) {
          if (group.samples == 0) continue;
          colour = colour + (sample_weight * group.samples) *
                                Shade(scene, group.hit, origin, group.ray, focal);
        }
        image[u] = cv::Vec3b(Quantise(colour.b), Quantise(colour.g), Quantise(colour.r));
      }
    }
  });
  return view;
}

}  // namespace

SyntheticFrame RenderFrame(const Scene& scene, const SyntheticSequenceOptions& options, int frame) {
  if (frame < 0 || frame >= options.num_frames) {
    throw std::invalid_argument(
        fmt::format("synthetic sequence: frame {} is not in 0..{}", frame, options.num_frames - 1));
  }
  const SyntheticCamera camera = SyntheticSequenceCamera(options);
  const float z = static_cast<float>(frame * options.metres_per_frame);
  SyntheticFrame result;
  result.left = RenderView(scene, camera, {0.f, 0.f, z}, options);
  result.right = RenderView(scene, camera, {static_cast<float>(camera.baseline), 0.f, z}, options);
  return result;
}

}  // namespace depth_hints::synthetic
