// Loads pretrained weights (e.g. torchvision's ImageNet ResNets) into a module by parameter and
// buffer name. Two file kinds, told apart by content:
//   - a TorchScript module: torch.jit.save(torch.jit.script(model), "resnet18.ts")
//   - a state dict as a plain dict: torch.save(dict(model.state_dict()), "resnet18.pt") (LibTorch
//     1.13's unpickler cannot read the OrderedDict state_dict() returns)
// Names in the file the module lacks (torchvision's classifier "fc.*") are ignored and
// reported; a "module." prefix (DataParallel) is stripped. A module tensor missing from the file
// or with another shape is an Error naming the file and the tensor, and the module is then left
// unchanged.
#pragma once

#include <torch/nn/module.h>

#include <string>
#include <vector>

namespace deepcap {

struct PretrainedWeightsReport {
  int loaded = 0;                    // parameters and buffers copied
  std::vector<std::string> ignored;  // file tensors the module has no use for
};

PretrainedWeightsReport LoadPretrainedWeights(const std::string& path, torch::nn::Module& module);

}  // namespace deepcap
