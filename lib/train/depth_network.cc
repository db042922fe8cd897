#include "train/depth_network.h"

#include <fmt/format.h>

#include <fstream>
#include <iterator>
#include <map>
#include <stdexcept>

namespace depth_hints {
namespace {

namespace nn = torch::nn;

constexpr int kEncoderChannels[5] = {64, 64, 128, 256, 512};
constexpr int kDecoderChannels[5] = {16, 32, 64, 128, 256};

nn::Conv2d Conv(int in, int out, int kernel, int stride, int padding, bool bias) {
  return nn::Conv2d(nn::Conv2dOptions(in, out, kernel).stride(stride).padding(padding).bias(bias));
}

// torchvision's BasicBlock: two 3x3 convolutions with batch norm and a residual connection.
class BasicBlockImpl : public nn::Module {
 public:
  BasicBlockImpl(int in, int out, int stride)
      // In declaration order, the order they are made and registered in (the checkpoints'
      // parameter order and the random initialisation depend on it).
      : conv1_(register_module("conv1", Conv(in, out, 3, stride, 1, false))),
        conv2_(register_module("conv2", Conv(out, out, 3, 1, 1, false))),
        bn1_(register_module("bn1", nn::BatchNorm2d(out))),
        bn2_(register_module("bn2", nn::BatchNorm2d(out))) {
    if (stride != 1 || in != out) {
      downsample_ = register_module(
          "downsample", nn::Sequential(Conv(in, out, 1, stride, 0, false), nn::BatchNorm2d(out)));
    }
  }

  torch::Tensor forward(const torch::Tensor& x) {
    torch::Tensor y = torch::relu(bn1_(conv1_(x)));
    y = bn2_(conv2_(y));
    return torch::relu(y + (downsample_ ? downsample_->forward(x) : x));
  }

 private:
  nn::Conv2d conv1_, conv2_;
  nn::BatchNorm2d bn1_, bn2_;
  nn::Sequential downsample_{nullptr};
};
TORCH_MODULE(BasicBlock);

nn::Sequential ResNetLayer(int in, int out, int stride) {
  return nn::Sequential(BasicBlock(in, out, stride), BasicBlock(out, out, 1));
}

// monodepth2's Conv3x3: reflection padding, then a 3x3 convolution with bias.
nn::Sequential PaddedConv3x3(int in, int out) {
  return nn::Sequential(nn::ReflectionPad2d(1), Conv(in, out, 3, 1, 0, true));
}

nn::Sequential ConvBlock(int in, int out) {
  nn::Sequential block = PaddedConv3x3(in, out);
  block->push_back(nn::ELU(nn::ELUOptions().inplace(true)));
  return block;
}

}  // namespace

DepthNetworkImpl::DepthNetworkImpl() {
  auto encoder = register_module("encoder", std::make_shared<nn::Module>());
  conv1_ = encoder->register_module("conv1", Conv(3, 64, 7, 2, 3, false));
  bn1_ = encoder->register_module("bn1", nn::BatchNorm2d(64));
  for (int i = 1; i <= 4; ++i) {
    layers_.push_back(encoder->register_module(
        fmt::format("layer{}", i),
        ResNetLayer(kEncoderChannels[i - 1], kEncoderChannels[i], i == 1 ? 1 : 2)));
  }
  // torchvision's initialisation of a ResNet trained from scratch.
  for (auto& module : encoder->modules(/*include_self=*/false)) {
    if (auto* conv = module->as<nn::Conv2d>()) {
      nn::init::kaiming_normal_(conv->weight, 0.0, torch::kFanOut, torch::kReLU);
    } else if (auto* bn = module->as<nn::BatchNorm2d>()) {
      nn::init::ones_(bn->weight);
      nn::init::zeros_(bn->bias);
    }
  }

  auto decoder = register_module("decoder", std::make_shared<nn::Module>());
  upconv_before_skip_.resize(5);
  upconv_after_skip_.resize(5);
  disparity_conv_.resize(kNumScales);
  for (int i = 4; i >= 0; --i) {
    const int in = i == 4 ? kEncoderChannels[4] : kDecoderChannels[i + 1];
    upconv_before_skip_[i] =
        decoder->register_module(fmt::format("upconv_{}_0", i), ConvBlock(in, kDecoderChannels[i]));
    const int skip = i > 0 ? kEncoderChannels[i - 1] : 0;
    upconv_after_skip_[i] = decoder->register_module(
        fmt::format("upconv_{}_1", i), ConvBlock(kDecoderChannels[i] + skip, kDecoderChannels[i]));
    if (i < kNumScales) {
      disparity_conv_[i] = decoder->register_module(fmt::format("dispconv_{}", i),
                                                    PaddedConv3x3(kDecoderChannels[i], 1));
    }
  }
}

std::vector<torch::Tensor> DepthNetworkImpl::forward(const torch::Tensor& images) {
  TORCH_CHECK(images.dim() == 4 && images.size(1) == 3 && images.size(2) % 32 == 0 &&
                  images.size(3) % 32 == 0,
              "DepthNetwork: input must be B x 3 x H x W with H and W multiples of 32, got ",
              images.sizes());
  std::vector<torch::Tensor> features;
  torch::Tensor x = (images - 0.45) / 0.225;
  features.push_back(torch::relu(bn1_(conv1_(x))));
  x = torch::max_pool2d(features.back(), 3, 2, 1);
  for (auto& layer : layers_) {
    x = layer->forward(x);
    features.push_back(x);
  }
  std::vector<torch::Tensor> disparities(kNumScales);
  x = features[4];
  for (int i = 4; i >= 0; --i) {
    x = upconv_before_skip_[i]->forward(x);
    x = torch::upsample_nearest2d(x, {x.size(2) * 2, x.size(3) * 2});
    if (i > 0) x = torch::cat({x, features[i - 1]}, 1);
    x = upconv_after_skip_[i]->forward(x);
    if (i < kNumScales) disparities[i] = torch::sigmoid(disparity_conv_[i]->forward(x));
  }
  return disparities;
}

torch::Tensor ScaledDisparity(const torch::Tensor& sigmoid) {
  constexpr float kMinDisparity = 1.f / kMaxDepth;
  constexpr float kMaxDisparity = 1.f / kMinDepth;
  return kMinDisparity + (kMaxDisparity - kMinDisparity) * sigmoid;
}

torch::Tensor DepthFromSigmoid(const torch::Tensor& sigmoid) {
  return 1.0 / ScaledDisparity(sigmoid);
}

void LoadEncoderWeights(DepthNetwork& network, const std::string& path) {
  std::ifstream file(path, std::ios::binary);
  if (!file) throw std::runtime_error(fmt::format("{}: cannot open the encoder weights", path));
  const std::vector<char> bytes((std::istreambuf_iterator<char>(file)),
                                std::istreambuf_iterator<char>());
  c10::IValue state;
  try {
    state = torch::pickle_load(bytes);
  } catch (const c10::Error& error) {
    throw std::runtime_error(fmt::format("{}: not a state dict written by torch.save ({})", path,
                                         error.what_without_backtrace()));
  }
  if (!state.isGenericDict()) {
    throw std::runtime_error(fmt::format("{}: holds no state dict (a dict of tensors)", path));
  }
  std::map<std::string, torch::Tensor> tensors;
  for (const auto& entry : state.toGenericDict()) {
    if (entry.key().isString() && entry.value().isTensor()) {
      tensors[entry.key().toStringRef()] = entry.value().toTensor();
    }
  }
  torch::NoGradGuard no_grad;
  const std::string prefix = "encoder.";
  auto copy_all = [&](const torch::OrderedDict<std::string, torch::Tensor>& targets) {
    for (const auto& target : targets) {
      if (target.key().rfind(prefix, 0) != 0) continue;
      const std::string name = target.key().substr(prefix.size());
      const auto found = tensors.find(name);
      if (found == tensors.end()) {
        throw std::runtime_error(fmt::format("{}: no tensor '{}' for the encoder", path, name));
      }
      if (found->second.sizes() != target.value().sizes()) {
        throw std::runtime_error(fmt::format("{}: '{}' has shape {}, the encoder needs {}", path,
                                             name, fmt::join(found->second.sizes(), "x"),
                                             fmt::join(target.value().sizes(), "x")));
      }
      target.value().copy_(found->second);
    }
  };
  copy_all(network->named_parameters());
  copy_all(network->named_buffers());
}

}  // namespace depth_hints
