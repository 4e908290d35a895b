#include "learn/pretrained_weights.h"

#include <torch/script.h>
#include <torch/serialize.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>

#include "core/error.h"

namespace deepcap {
namespace {

using NamedTensors = std::map<std::string, torch::Tensor>;

std::string StripPrefix(const std::string& name) {
  const std::string prefix = "module.";
  return name.rfind(prefix, 0) == 0 ? name.substr(prefix.size()) : name;
}

bool ReadTorchScript(const std::string& path, NamedTensors* tensors, std::string* why) {
  try {
    torch::jit::Module module = torch::jit::load(path, torch::kCPU);
    for (const auto& p : module.named_parameters(true)) (*tensors)[StripPrefix(p.name)] = p.value;
    for (const auto& b : module.named_buffers(true)) (*tensors)[StripPrefix(b.name)] = b.value;
    return true;
  } catch (const c10::Error& e) {
    *why = e.what_without_backtrace();
    return false;
  }
}

bool ReadStateDict(const std::string& path, NamedTensors* tensors, std::string* why) {
  std::ifstream in(path, std::ios::binary);
  const std::vector<char> bytes((std::istreambuf_iterator<char>(in)),
                                std::istreambuf_iterator<char>());
  try {
    const c10::IValue value = torch::pickle_load(bytes);
    if (!value.isGenericDict()) {
      *why = "the pickled object is not a dictionary";
      return false;
    }
    for (const auto& entry : value.toGenericDict()) {
      if (!entry.key().isString() || !entry.value().isTensor()) {
        *why = "a dictionary entry is not a name and a tensor";
        return false;
      }
      (*tensors)[StripPrefix(entry.key().toStringRef())] = entry.value().toTensor();
    }
    return true;
  } catch (const c10::Error& e) {
    *why = e.what_without_backtrace();
    return false;
  }
}

std::string FirstLine(const std::string& text) { return text.substr(0, text.find('\n')); }

std::string ShapeText(const torch::Tensor& t) {
  std::string text = "[";
  for (int64_t d = 0; d < t.dim(); ++d) text += (d ? ", " : "") + std::to_string(t.size(d));
  return text + "]";
}

}  // namespace

PretrainedWeightsReport LoadPretrainedWeights(const std::string& path, torch::nn::Module& module) {
  if (!std::filesystem::is_regular_file(path)) throw Error(path + ": no such file");
  NamedTensors file;
  std::string script_why, dict_why;
  if (!ReadTorchScript(path, &file, &script_why) && !ReadStateDict(path, &file, &dict_why))
    throw Error(path +
                ": expected a TorchScript module or a state dict saved with torch.save (as "
                "TorchScript: " +
                FirstLine(script_why) + "; as a state dict: " + FirstLine(dict_why) +
                "; LibTorch reads a plain dict: torch.save(dict(model.state_dict()), FILE))");

  std::map<std::string, torch::Tensor> targets;
  for (const auto& p : module.named_parameters(true)) targets[p.key()] = p.value();
  for (const auto& b : module.named_buffers(true)) targets[b.key()] = b.value();
  for (const auto& [name, target] : targets) {  // every check before the first copy
    const auto it = file.find(name);
    if (it == file.end()) throw Error(path + ": no tensor '" + name + "' for the network");
    if (!it->second.sizes().equals(target.sizes()))
      throw Error(path + ": tensor '" + name + "' has shape " + ShapeText(it->second) +
                  ", the network expects " + ShapeText(target));
  }
  PretrainedWeightsReport report;
  torch::NoGradGuard no_grad;
  for (auto& [name, target] : targets) {
    target.copy_(file.at(name).to(target.device(), target.scalar_type()));
    ++report.loaded;
  }
  for (const auto& [name, tensor] : file)
    if (!targets.count(name)) report.ignored.push_back(name);
  return report;
}

}  // namespace deepcap
