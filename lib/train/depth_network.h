// The depth network of monodepth2 (Godard et al. 2019) in the stereo setting of Depth Hints:
// a ResNet-18 encoder and a decoder with skip connections giving a sigmoid disparity at 4 scales.
#pragma once

#include <torch/torch.h>

#include <string>
#include <vector>

namespace depth_hints {

constexpr int kNumScales = 4;      // disparity outputs at 1, 1/2, 1/4 and 1/8 of the input size
constexpr float kMinDepth = 0.1f;  // disp_to_depth range, in the hints' 0.1-baseline units
constexpr float kMaxDepth = 100.f;
// Input sides are multiples of 32 (the encoder's stride) of at least 64: the decoder pads its
// 1/32-scale features by reflection, which needs them 2 pixels wide and high.
constexpr int kInputSideMultiple = 32;
constexpr int kMinInputSide = 64;

// Input height and width must be multiples of 32. Parameter names of the encoder are those of
// torchvision's resnet18 under "encoder." (conv1, bn1, layer1.0.conv1, ...).
class DepthNetworkImpl : public torch::nn::Module {
 public:
  DepthNetworkImpl();
  // images: B x 3 x H x W RGB in [0, 1]. Returns kNumScales sigmoid disparities, scale s of
  // size B x 1 x H/2^s x W/2^s.
  std::vector<torch::Tensor> forward(const torch::Tensor& images);

 private:
  torch::nn::Conv2d conv1_{nullptr};
  torch::nn::BatchNorm2d bn1_{nullptr};
  std::vector<torch::nn::Sequential> layers_;  // encoder layer1 .. layer4
  // Decoder, index i = 4 .. 0 as in monodepth2 (upconv_i_0, upconv_i_1, dispconv_i).
  std::vector<torch::nn::Sequential> upconv_before_skip_, upconv_after_skip_, disparity_conv_;
};
TORCH_MODULE(DepthNetwork);

// monodepth2's disp_to_depth: the sigmoid maps linearly to disparity in [1/kMaxDepth,
// 1/kMinDepth]; depth is its inverse.
torch::Tensor ScaledDisparity(const torch::Tensor& sigmoid);
torch::Tensor DepthFromSigmoid(const torch::Tensor& sigmoid);

// Copies the parameters and batch-norm statistics of a torchvision resnet18 state dict (a file
// written by Python's torch.save(model.state_dict(), path)) into the encoder; the fc layer is
// ignored. Throws std::runtime_error naming the file on a read failure, a missing or extra
// encoder tensor, or a shape mismatch.
void LoadEncoderWeights(DepthNetwork& network, const std::string& path);

}  // namespace depth_hints
