#include "learn/sync_batch_norm.h"

#include <torch/autograd.h>
#include <torch/torch.h>

#include <cstdint>
#include <vector>

#include "core/error.h"

namespace deepcap {
namespace {

// Per channel (dimension 1) values shaped to broadcast over x.
torch::Tensor PerChannel(const torch::Tensor& values, const torch::Tensor& x) {
  std::vector<int64_t> shape(x.dim(), 1);
  shape[1] = x.size(1);
  return values.view(shape);
}

std::vector<int64_t> ReducedDims(const torch::Tensor& x) {
  std::vector<int64_t> dims;
  for (int64_t d = 0; d < x.dim(); ++d)
    if (d != 1) dims.push_back(d);
  return dims;
}

// y = (x - mean) / sqrt(var + eps) * weight + bias with the combined batch's mean and variance
// (given), by torch's fused kernels: the forward pass is batch norm in eval mode with them; the
// backward pass is eval mode's (w invstd g, and this process's sums of g and g xhat) plus the
// statistics' share, from those sums added over the processes.
class SyncBatchNormFunction final : public torch::autograd::Function<SyncBatchNormFunction> {
 public:
  static torch::Tensor forward(torch::autograd::AutogradContext* context, torch::Tensor x,
                               torch::Tensor weight, torch::Tensor bias, torch::Tensor mean,
                               torch::Tensor var, double eps, double count, const ProcessSum* sum) {
    context->save_for_backward({x, weight, mean, var});
    context->saved_data["eps"] = eps;
    context->saved_data["count"] = count;
    context->saved_data["sum"] = static_cast<int64_t>(reinterpret_cast<intptr_t>(sum));
    return torch::batch_norm(x, weight, bias, mean, var, /*training=*/false, 0.0, eps,
                             /*cudnn_enabled=*/false);
  }

  static torch::autograd::variable_list backward(torch::autograd::AutogradContext* context,
                                                 torch::autograd::variable_list grad_outputs) {
    const auto saved = context->get_saved_variables();
    const torch::Tensor &x = saved[0], &weight = saved[1], &mean = saved[2], &var = saved[3];
    const double eps = context->saved_data["eps"].toDouble();
    const double count = context->saved_data["count"].toDouble();
    const auto* sum = reinterpret_cast<const ProcessSum*>(context->saved_data["sum"].toInt());
    // grad_x = w invstd (g - mean(g) - xhat mean(g xhat)), the means over every process's
    // samples; eval mode's backward gives w invstd g and this process's sum(g xhat), sum(g).
    auto [grad_x, sum_g_xhat, sum_g] =
        at::native_batch_norm_backward(grad_outputs[0], x, weight, mean, var, {}, {},
                                       /*train=*/false, eps, {true, true, true});
    const int64_t channels = x.size(1);
    torch::Tensor both = torch::cat({sum_g, sum_g_xhat}).to(torch::kDouble);
    (*sum)(both);
    both = (both / count).to(x.scalar_type());
    const torch::Tensor mean_g = both.narrow(0, 0, channels);
    const torch::Tensor mean_g_xhat = both.narrow(0, channels, channels);
    // w invstd (mean(g) + xhat mean(g xhat)) = a + k x per channel, with xhat = (x - mean) invstd.
    const torch::Tensor invstd = (var + eps).rsqrt();
    const torch::Tensor k = weight * invstd * invstd * mean_g_xhat;
    const torch::Tensor a = weight * invstd * mean_g - k * mean;
    grad_x.sub_(PerChannel(a, x)).addcmul_(x, PerChannel(k, x), -1);
    return {grad_x,          sum_g_xhat,      sum_g,           torch::Tensor(),
            torch::Tensor(), torch::Tensor(), torch::Tensor(), torch::Tensor()};
  }
};

}  // namespace

torch::Tensor SyncBatchNorm(torch::nn::BatchNorm2dImpl& bn, const torch::Tensor& x,
                            const ProcessSum& sum) {
  if (!sum || !bn.is_training()) return bn.forward(x);
  if (!bn.options.affine()) throw Error("SyncBatchNorm: expected an affine batch norm");
  if (x.dim() < 2) throw Error("SyncBatchNorm: expected an input [B, C, ...]");
  const int64_t channels = x.size(1);
  const std::vector<int64_t> dims = ReducedDims(x);
  torch::Tensor mean, var;
  double count = 0;
  {
    torch::NoGradGuard no_grad;
    // This process's mean and variance (one pass), combined over the processes in double:
    // sum n_r m_r, sum n_r (v_r + m_r^2), sum n_r.
    const double n = static_cast<double>(x.numel() / channels);
    const auto [local_var, local_mean] = torch::var_mean(x, dims, /*unbiased=*/false);
    const torch::Tensor m = local_mean.to(torch::kDouble);
    torch::Tensor stats = torch::cat({m * n, (local_var.to(torch::kDouble) + m.square()) * n,
                                      torch::full({1}, n, torch::kDouble)});
    sum(stats);
    count = stats[2 * channels].item<double>();
    if (count <= 1) throw Error("SyncBatchNorm: expected more than one value per channel");
    const torch::Tensor mean_d = stats.narrow(0, 0, channels) / count;
    const torch::Tensor var_d =
        (stats.narrow(0, channels, channels) / count - mean_d.square()).clamp_min(0.0);
    mean = mean_d.to(x.scalar_type());
    var = var_d.to(x.scalar_type());
    if (bn.options.track_running_stats()) {
      bn.num_batches_tracked += 1;
      const double factor = bn.options.momentum().has_value()
                                ? *bn.options.momentum()
                                : 1.0 / bn.num_batches_tracked.item<double>();
      bn.running_mean.mul_(1 - factor).add_(mean_d.to(bn.running_mean.scalar_type()), factor);
      bn.running_var.mul_(1 - factor)
          .add_((var_d * (count / (count - 1))).to(bn.running_var.scalar_type()), factor);
    }
  }
  return SyncBatchNormFunction::apply(x, bn.weight, bn.bias, mean, var, bn.options.eps(), count,
                                      &sum);
}

}  // namespace deepcap
