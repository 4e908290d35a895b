#include "learn/energy_bridge.h"

#include <torch/autograd.h>
#include <torch/torch.h>

#include <string>

#include "core/error.h"

namespace deepcap {
namespace {

struct BridgeCall {
  const std::vector<EnergySample>* samples;
  const BridgeLayout* layout;
  EnergyPool* pool;
  BridgeResult* result;
};

class EnergyFunction final : public torch::autograd::Function<EnergyFunction> {
 public:
  static torch::Tensor forward(torch::autograd::AutogradContext* context, torch::Tensor outputs,
                               BridgeCall call) {
    const std::vector<EnergySample>& samples = *call.samples;
    const BridgeLayout& layout = *call.layout;
    const int batch = static_cast<int>(samples.size());
    const int columns = static_cast<int>(layout.indices.size());
    if (outputs.dim() != 2 || outputs.size(0) != batch || outputs.size(1) != columns) {
      throw Error("energy bridge: expected outputs of shape [" + std::to_string(batch) + ", " +
                  std::to_string(columns) + "]");
    }
    const torch::Tensor values = outputs.detach().to(torch::kCPU, torch::kDouble).contiguous();
    const double* v = values.data_ptr<double>();
    // Each sample's parameters: its own values, the outputs written over the mapped entries.
    const FrameParameters& p = call.pool->energy(0).parameters();
    const int size = p.GroupsSize(layout.groups);
    std::vector<Eigen::VectorXd> group_values(batch);
    std::vector<EnergySample> with_outputs = samples;
    for (int s = 0; s < batch; ++s) {
      Eigen::VectorXd& g = group_values[s];
      g.resize(size);
      int offset = 0;
      const EnergySample& sample = samples[s];
      auto take = [&](ParameterGroup group, const double* given, const double* fallback, int n,
                      const double** slot) {
        if (!(layout.groups & group)) return;
        for (int i = 0; i < n; ++i) g[offset + i] = given ? given[i] : fallback ? fallback[i] : 0.0;
        *slot = g.data() + offset;
        offset += n;
      };
      const Eigen::VectorXd& rest = call.pool->energy(0).state().character().rest_dofs;
      EnergySample& out = with_outputs[s];
      take(kDofsGroup, sample.dofs, rest.data(), p.NumDofs(), &out.dofs);
      take(kTranslationGroup, sample.translation, nullptr, 3, &out.translation);
      take(kNodeEulerGroup, sample.node_euler, nullptr, 3 * p.NumNodes(), &out.node_euler);
      take(kNodeTranslationGroup, sample.node_translation, nullptr, 3 * p.NumNodes(),
           &out.node_translation);
      for (int j = 0; j < columns; ++j) {
        const int index = layout.indices[j];
        if (index < 0 || index >= size) throw Error("energy bridge: output index out of range");
        g[index] = v[s * columns + j];
      }
    }
    BridgeResult local;
    BridgeResult& result = call.result ? *call.result : local;
    call.pool->Evaluate(with_outputs, layout.groups, &result.evaluation);
    int evaluated = 0;
    for (int s = 0; s < batch; ++s) {
      if (result.evaluation.errors[s].empty()) {
        ++evaluated;
      } else if (!layout.skip_failed_samples) {
        throw Error("energy bridge: sample " + std::to_string(s) + ": " +
                    result.evaluation.errors[s]);
      }
    }
    if (evaluated == 0)
      throw Error("energy bridge: no sample of the batch can be evaluated: " +
                  result.evaluation.errors[0]);
    // d loss / d outputs[s][j] = gradient_s[indices[j]] / (samples evaluated); a failed
    // sample's costs and gradients are zero.
    torch::Tensor gradient = torch::empty({batch, columns}, torch::kDouble);
    double* d = gradient.data_ptr<double>();
    for (int s = 0; s < batch; ++s)
      for (int j = 0; j < columns; ++j)
        d[s * columns + j] = result.evaluation.gradients(s, layout.indices[j]) / evaluated;
    context->saved_data["gradient"] = gradient.to(outputs.options());
    const double loss = result.evaluation.costs.sum() / evaluated;
    return torch::full({}, loss, outputs.options());
  }

  static torch::autograd::variable_list backward(torch::autograd::AutogradContext* context,
                                                 torch::autograd::variable_list grad_outputs) {
    const torch::Tensor gradient = context->saved_data["gradient"].toTensor();
    return {grad_outputs[0] * gradient, torch::Tensor()};
  }
};

}  // namespace

at::Tensor EnergyLoss(const at::Tensor& outputs, const std::vector<EnergySample>& samples,
                      const BridgeLayout& layout, EnergyPool* pool, BridgeResult* result) {
  if (samples.empty()) throw Error("energy bridge: expected at least one sample");
  return EnergyFunction::apply(outputs, BridgeCall{&samples, &layout, pool, result});
}

}  // namespace deepcap
