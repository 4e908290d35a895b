#include "learn/pretrained_weights.h"

#include <gtest/gtest.h>
#include <torch/script.h>
#include <torch/serialize.h>
#include <torch/torch.h>

#include <filesystem>
#include <fstream>

#include "core/error.h"
#include "learn/resnet.h"

namespace deepcap {
namespace {

std::string TempPath(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("deepcap_pretrained_" + name)).string();
}

// A TorchScript module with `module`'s hierarchy, parameters and buffers, as torch.jit.save
// writes a scripted torchvision model, plus a classifier the backbone lacks.
torch::jit::Module ToScript(const torch::nn::Module& module, const std::string& type) {
  torch::jit::Module script(c10::QualifiedName("__torch__." + type),
                            std::make_shared<torch::jit::CompilationUnit>(), true);
  for (const auto& p : module.named_parameters(false))
    script.register_parameter(p.key(), p.value(), false);
  for (const auto& b : module.named_buffers(false)) script.register_buffer(b.key(), b.value());
  for (const auto& child : module.named_children())
    script.register_module(child.key(), ToScript(*child.value(), type + "_" + child.key()));
  return script;
}

void ExpectSameTensors(torch::nn::Module& a, torch::nn::Module& b) {
  const auto pa = a.named_parameters(), pb = b.named_parameters();
  ASSERT_EQ(pa.size(), pb.size());
  for (const auto& p : pa) EXPECT_TRUE(torch::equal(p.value(), pb[p.key()])) << p.key();
  const auto ba = a.named_buffers(), bb = b.named_buffers();
  for (const auto& p : ba) EXPECT_TRUE(torch::equal(p.value(), bb[p.key()])) << p.key();
}

ResNet TrainedLooking(int seed) {
  torch::manual_seed(seed);
  ResNet net(ResNetDepth::k18, 4);
  torch::NoGradGuard no_grad;
  for (auto& b : net->named_buffers())
    if (b.key().find("running_mean") != std::string::npos) b.value().uniform_(-1, 1);
  return net;
}

TEST(PretrainedWeights, LoadsAStateDict) {
  ResNet source = TrainedLooking(1), target = TrainedLooking(2);
  c10::Dict<std::string, at::Tensor> dict;
  for (const auto& p : source->named_parameters()) dict.insert("module." + p.key(), p.value());
  for (const auto& b : source->named_buffers()) dict.insert("module." + b.key(), b.value());
  dict.insert("fc.weight", torch::zeros({10, 32}));
  const std::vector<char> bytes = torch::pickle_save(c10::IValue(dict));
  const std::string path = TempPath("state.pt");
  std::ofstream(path, std::ios::binary).write(bytes.data(), bytes.size());
  const PretrainedWeightsReport report = LoadPretrainedWeights(path, *target);
  ExpectSameTensors(*source, *target);
  EXPECT_EQ(report.loaded,
            static_cast<int>(source->named_parameters().size() + source->named_buffers().size()));
  EXPECT_EQ(report.ignored, std::vector<std::string>{"fc.weight"});
  std::filesystem::remove(path);
}

TEST(PretrainedWeights, LoadsATorchScriptModule) {
  ResNet source = TrainedLooking(3), target = TrainedLooking(4);
  torch::jit::Module script = ToScript(*source, "ResNet");
  const std::string path = TempPath("script.ts");
  script.save(path);
  LoadPretrainedWeights(path, *target);
  ExpectSameTensors(*source, *target);
  // The loaded network computes what the source computes.
  source->eval();
  target->eval();
  const torch::Tensor x = torch::randn({1, 3, 32, 32});
  EXPECT_TRUE(torch::allclose(source->forward(x), target->forward(x)));
  std::filesystem::remove(path);
}

TEST(PretrainedWeights, RefusesOtherShapesAndOtherFiles) {
  torch::manual_seed(5);
  ResNet wide(ResNetDepth::k18, 8), narrow = TrainedLooking(6), untouched = TrainedLooking(6);
  const std::string path = TempPath("wide.ts");
  ToScript(*wide, "Wide").save(path);
  try {
    LoadPretrainedWeights(path, *narrow);
    FAIL() << "a wider network's weights were accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("has shape"), std::string::npos) << e.what();
  }
  ExpectSameTensors(*narrow, *untouched);  // nothing half-copied
  std::ofstream(path) << "not a model\n";
  EXPECT_THROW(LoadPretrainedWeights(path, *narrow), Error);
  std::filesystem::remove(path);
  EXPECT_THROW(LoadPretrainedWeights(path, *narrow), Error);
}

}  // namespace
}  // namespace deepcap
