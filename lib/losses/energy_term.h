// The interface every loss term of a FrameEnergy implements: the parameter groups its residual
// blocks touch, what of the shared model it reads, how it adds its residual blocks (once, when
// the energy is built) and how it takes another frame's or sample's observations (in place, for
// a reused energy). A term keeps its own options; a new term needs only its own files and a
// registration line in loss_terms.cc (or is passed to FrameEnergy directly).
#pragma once

#include <ceres/cost_function.h>
#include <ceres/loss_function.h>

#include <memory>
#include <vector>

#include "losses/frame_state.h"
#include "losses/observations.h"

namespace deepcap {

// Where a term puts its residual blocks; the energy owns what it is given.
class ResidualBlockSink {
 public:
  virtual ~ResidualBlockSink() = default;
  // `parameters` point into the energy's FrameParameters (context.state.parameters()); `loss`
  // may be null.
  virtual void Add(std::unique_ptr<ceres::CostFunction> cost,
                   std::unique_ptr<ceres::LossFunction> loss,
                   const std::vector<double*>& parameters) = 0;
};

// What a term sees when it adds its blocks. References stay valid for the energy's life;
// `observations` is the energy's own copy, overwritten in place by FrameEnergy::SetObservations.
struct TermContext {
  const Character& character;
  const EmbeddedGraph* graph;
  const Rig& rig;
  FrameState& state;
  const FrameObservations& observations;
};

class EnergyTerm {
 public:
  virtual ~EnergyTerm() = default;

  // The name CostPerTerm reports ("keypoint", "limit", ...); unique within an energy.
  virtual const char* name() const = 0;
  // The ParameterGroup bits its blocks touch.
  virtual unsigned parameter_groups() const = 0;
  // What the shared model evaluation (FrameState) must provide to its functors.
  virtual ModelNeeds needs() const { return {}; }
  virtual void AddResidualBlocks(const TermContext& context, ResidualBlockSink* sink) = 0;
  // The energy's observations now hold another frame's or sample's (same cameras, landmarks).
  // Must not allocate once warm. Throws Error for observations the term cannot use.
  virtual void ObservationsChanged(const FrameObservations& /*observations*/) {}
  // lambda_m, one per landmark (terms without landmarks ignore it).
  virtual void SetLandmarkWeights(const std::vector<double>& /*lambda*/) {}
  // What a failed evaluation of one of its blocks most likely means, for the error message.
  virtual const char* FailureCause() const { return "a residual block failed to evaluate"; }
};

}  // namespace deepcap
