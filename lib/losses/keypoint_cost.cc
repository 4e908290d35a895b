#include "losses/keypoint_cost.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/error.h"
#include "model/kinematics.h"

namespace deepcap {
namespace {

// Per-thread buffers, so that Evaluate is const, thread-safe and allocation-free once warm.
struct Scratch {
  std::vector<RigidTransformd> world_from_joint;
  std::vector<Eigen::Vector3d> fk_landmarks;  // FK output, before world_from_model
  std::vector<Eigen::Vector3d> landmarks;     // P_m
  std::vector<Eigen::Vector3d> rotated;       // world_from_model * FK_m (x_m)
  std::vector<Eigen::Matrix<double, 2, 3>> projection_jacobians;  // scaled, [c M + m]
  Eigen::Matrix3Xd fk_columns;                                    // dFK_m / d dof per pattern entry
  Eigen::Matrix3Xd columns;               // dx_m / d dof = R_model * fk_columns
  Eigen::Matrix3Xd translation_jacobian;  // dt / d dofs, 3 x D
  // dP_m / d dofs, 3M x D; row-major so that the products stream along the DOFs.
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> landmark_jacobians;
};

Scratch& GetScratch() {
  thread_local Scratch scratch;
  return scratch;
}

}  // namespace

void KeypointCost::CopyDetections(const std::vector<std::vector<Eigen::Vector3d>>& keypoints) {
  const int num_cameras = NumCameras(), num_landmarks = NumLandmarks();
  if (static_cast<int>(keypoints.size()) != num_cameras) {
    throw Error("KeypointCost: expected keypoints for " + std::to_string(num_cameras) +
                " cameras, found " + std::to_string(keypoints.size()));
  }
  detections_.resize(num_cameras * num_landmarks);
  sigma_.resize(num_cameras * num_landmarks);
  for (int c = 0; c < num_cameras; ++c) {
    if (static_cast<int>(keypoints[c].size()) != num_landmarks) {
      throw Error("KeypointCost: camera " + rig_.cameras[c].name + ": expected " +
                  std::to_string(num_landmarks) + " keypoints, found " +
                  std::to_string(keypoints[c].size()));
    }
    for (int m = 0; m < num_landmarks; ++m) {
      const Eigen::Vector3d& k = keypoints[c][m];
      detections_[c * num_landmarks + m] = k.head<2>();
      // A non-finite detection counts as missing (the global alignment skips it too).
      sigma_[c * num_landmarks + m] = k.allFinite() ? EffectiveConfidence(k[2]) : 0.0;
    }
  }
  UpdateScales();
}

void KeypointCost::SetDetections(const std::vector<std::vector<Eigen::Vector3d>>& keypoints) {
  CopyDetections(keypoints);
  if (options_.translation == KeypointTranslation::kGlobalAlignment) {
    alignment_.Reset(rig_, keypoints, NumLandmarks(), kMinKeypointConfidence);
    UpdatePattern();
  }
}

KeypointCost::KeypointCost(const Skeleton& skeleton, const LandmarkSet& landmarks, const Rig& rig,
                           const FrameObservations& observations,
                           const KeypointCostOptions& options)
    : skeleton_(skeleton),
      landmarks_(landmarks),
      rig_(rig),
      options_(options),
      landmark_jacobian_(skeleton, landmarks) {
  const int num_cameras = NumCameras(), num_landmarks = NumLandmarks();
  if (static_cast<int>(observations.keypoints.size()) != num_cameras) {
    throw Error("KeypointCost: expected keypoints for " + std::to_string(num_cameras) +
                " cameras, found " + std::to_string(observations.keypoints.size()));
  }
  if (!(options.weight >= 0.0)) throw Error("KeypointCost: expected a non-negative weight");
  lambda_.assign(num_landmarks, 1.0);
  CopyDetections(observations.keypoints);

  set_num_residuals(2 * num_cameras * num_landmarks);
  mutable_parameter_block_sizes()->push_back(skeleton.NumDofs());
  const bool block_mode = options.translation == KeypointTranslation::kTranslationBlock;
  if (block_mode) mutable_parameter_block_sizes()->push_back(3);
  kept_entries_.reserve(landmark_jacobian_.entries().size());
  kept_begin_.reserve(num_landmarks + 1);
  moves_.resize(skeleton.NumDofs());
  alignment_runs_.reserve(skeleton.NumDofs());
  if (!block_mode)
    alignment_.Reset(rig_, observations.keypoints, num_landmarks, kMinKeypointConfidence);
  UpdatePattern();
}

void KeypointCost::UpdatePattern() {
  const int num_landmarks = NumLandmarks();
  const bool block_mode = options_.translation == KeypointTranslation::kTranslationBlock;
  const bool cancel_uniform = !block_mode && !alignment_.regularized();
  kept_entries_.clear();
  kept_begin_.clear();
  kept_begin_.push_back(0);
  for (int m = 0; m < num_landmarks; ++m) {
    for (int e = landmark_jacobian_.EntryBegin(m); e < landmark_jacobian_.EntryBegin(m + 1); ++e) {
      const int dof = landmark_jacobian_.entries()[e].dof;
      if (!(cancel_uniform && landmark_jacobian_.uniform_dofs()[dof])) kept_entries_.push_back(e);
    }
    kept_begin_.push_back(static_cast<int>(kept_entries_.size()));
  }
  alignment_runs_.clear();
  if (block_mode) return;
  // The DOFs that move a used landmark, as runs of consecutive DOFs; gaps of a few DOFs are
  // merged (their derivatives are exactly zero, and one longer vector loop is cheaper).
  std::fill(moves_.begin(), moves_.end(), 0);
  for (int m = 0; m < num_landmarks; ++m) {
    if (!alignment_.Uses(m)) continue;
    for (int k = kept_begin_[m]; k < kept_begin_[m + 1]; ++k) {
      moves_[landmark_jacobian_.entries()[kept_entries_[k]].dof] = 1;
    }
  }
  constexpr int kMaxMergedGap = 4;
  for (int d = 0; d < skeleton_.NumDofs(); ++d) {
    if (!moves_[d]) continue;
    if (!alignment_runs_.empty()) {
      auto& [begin, size] = alignment_runs_.back();
      if (d - (begin + size) <= kMaxMergedGap) {
        size = d - begin + 1;
        continue;
      }
    }
    alignment_runs_.push_back({d, 1});
  }
}

void KeypointCost::SetWorldFromModel(const RigidTransformd& world_from_model) {
  options_.world_from_model = world_from_model;
}

void KeypointCost::SetLandmarkWeights(const std::vector<double>& lambda) {
  if (static_cast<int>(lambda.size()) != NumLandmarks()) {
    throw Error("KeypointCost: expected " + std::to_string(NumLandmarks()) +
                " landmark weights, found " + std::to_string(lambda.size()));
  }
  for (double l : lambda) {
    if (!(l >= 0.0) || !std::isfinite(l)) {
      throw Error("KeypointCost: expected finite non-negative landmark weights, found " +
                  std::to_string(l));
    }
  }
  lambda_ = lambda;
  UpdateScales();
}

void KeypointCost::UpdateScales() {
  const int num_landmarks = NumLandmarks();
  scales_.resize(sigma_.size());
  for (size_t i = 0; i < sigma_.size(); ++i) {
    scales_[i] = std::sqrt(options_.weight * lambda_[i % num_landmarks] * sigma_[i]);
  }
}

void KeypointCost::LandmarksInWorld(double const* const* parameters,
                                    std::vector<Eigen::Vector3d>* landmarks,
                                    Eigen::Vector3d* translation) const {
  std::vector<RigidTransformd> world_from_joint;
  ComputeWorldFromJoint(skeleton_, parameters[0], &world_from_joint);
  LandmarkPositions(skeleton_, landmarks_, world_from_joint, landmarks);
  for (Eigen::Vector3d& p : *landmarks) p = options_.world_from_model * p;
  const Eigen::Vector3d t = options_.translation == KeypointTranslation::kTranslationBlock
                                ? Eigen::Vector3d(Eigen::Map<const Eigen::Vector3d>(parameters[1]))
                                : alignment_.Translation(*landmarks);
  for (Eigen::Vector3d& p : *landmarks) p += t;
  if (translation != nullptr) *translation = t;
}

bool KeypointCost::Evaluate(double const* const* parameters, double* residuals,
                            double** jacobians) const {
  Scratch& s = GetScratch();
  const int num_cameras = NumCameras(), num_landmarks = NumLandmarks();
  const int num_dofs = skeleton_.NumDofs();
  const bool block_mode = options_.translation == KeypointTranslation::kTranslationBlock;
  const Eigen::Matrix3d& model_rotation = options_.world_from_model.rotation;

  ComputeWorldFromJoint(skeleton_, parameters[0], &s.world_from_joint);
  LandmarkPositions(skeleton_, landmarks_, s.world_from_joint, &s.fk_landmarks);
  s.rotated.resize(num_landmarks);
  for (int m = 0; m < num_landmarks; ++m)
    s.rotated[m] = options_.world_from_model * s.fk_landmarks[m];
  const Eigen::Vector3d t = block_mode
                                ? Eigen::Vector3d(Eigen::Map<const Eigen::Vector3d>(parameters[1]))
                                : alignment_.Translation(s.rotated);
  s.landmarks.resize(num_landmarks);
  for (int m = 0; m < num_landmarks; ++m) s.landmarks[m] = s.rotated[m] + t;

  const bool dof_jacobian = jacobians != nullptr && jacobians[0] != nullptr;
  const bool t_jacobian = jacobians != nullptr && block_mode && jacobians[1] != nullptr;
  const bool any_jacobian = dof_jacobian || t_jacobian;
  if (any_jacobian) s.projection_jacobians.resize(num_cameras * num_landmarks);

  for (int c = 0; c < num_cameras; ++c) {
    const Camera& camera = rig_.cameras[c];
    for (int m = 0; m < num_landmarks; ++m) {
      const int i = c * num_landmarks + m;
      double* r = residuals + 2 * i;
      const double scale = scales_[i];
      if (scale == 0.0) {
        r[0] = r[1] = 0.0;
        continue;
      }
      const Eigen::Vector3d p = camera.cam_from_world * s.landmarks[m];
      if (!(p[2] > 0.0)) return false;  // behind the camera: the projection means nothing
      const Eigen::Vector2d pixel = camera.ProjectFromCamera(p);
      r[0] = scale * (pixel[0] - detections_[i][0]);
      r[1] = scale * (pixel[1] - detections_[i][1]);
      if (any_jacobian) s.projection_jacobians[i] = scale * camera.ProjectJacobian(s.landmarks[m]);
    }
  }

  if (t_jacobian) {
    Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>> jt(jacobians[1],
                                                                             num_residuals(), 3);
    for (int i = 0; i < num_cameras * num_landmarks; ++i) {
      if (scales_[i] == 0.0) {
        jt.middleRows<2>(2 * i).setZero();
      } else {
        jt.middleRows<2>(2 * i) = s.projection_jacobians[i];
      }
    }
  }
  if (!dof_jacobian) return true;

  // d x_m / d dof per pattern entry, rotated into the world.
  landmark_jacobian_.ComputeSparse(s.world_from_joint, s.fk_landmarks, &s.fk_columns);
  s.columns.resize(3, s.fk_columns.cols());
  s.columns.noalias() = model_rotation * s.fk_columns;
  const auto& entries = landmark_jacobian_.entries();

  if (block_mode) {
    // dP_m / d dof is sparse (10-25 DOFs): zero the rows, then scatter.
    for (int c = 0; c < num_cameras; ++c) {
      for (int m = 0; m < num_landmarks; ++m) {
        const int i = c * num_landmarks + m;
        double* row0 = jacobians[0] + (2 * i) * num_dofs;
        double* row1 = row0 + num_dofs;
        std::fill(row0, row1 + num_dofs, 0.0);
        if (scales_[i] == 0.0) continue;
        const Eigen::Matrix<double, 2, 3>& jp = s.projection_jacobians[i];
        for (int k = kept_begin_[m]; k < kept_begin_[m + 1]; ++k) {
          const int e = kept_entries_[k];
          const Eigen::Vector3d dx = s.columns.col(e);
          row0[entries[e].dof] = jp.row(0).dot(dx);
          row1[entries[e].dof] = jp.row(1).dot(dx);
        }
      }
    }
    return true;
  }

  // Global alignment: dP_m / d dof = dx_m / d dof + dt / d dof, dense over the DOFs that move any
  // used landmark (alignment_runs_). dt / d dof = sum_n G_n dx_n / d dof.
  s.translation_jacobian.setZero(3, num_dofs);
  for (int n = 0; n < num_landmarks; ++n) {
    if (!alignment_.Uses(n)) continue;
    const Eigen::Matrix3d& g = alignment_.TranslationJacobian(n);
    for (int k = kept_begin_[n]; k < kept_begin_[n + 1]; ++k) {
      const int e = kept_entries_[k];
      s.translation_jacobian.col(entries[e].dof).noalias() += g * s.columns.col(e);
    }
  }
  s.landmark_jacobians.resize(3 * num_landmarks, num_dofs);
  for (int m = 0; m < num_landmarks; ++m) {
    if (!alignment_.Uses(m)) continue;  // no residual of m is active
    auto jm = s.landmark_jacobians.middleRows<3>(3 * m);
    for (const auto& [begin, size] : alignment_runs_) {
      jm.middleCols(begin, size) = s.translation_jacobian.middleCols(begin, size);
    }
    for (int k = kept_begin_[m]; k < kept_begin_[m + 1]; ++k) {
      const int e = kept_entries_[k];
      jm.col(entries[e].dof) += s.columns.col(e);
    }
  }
  for (int c = 0; c < num_cameras; ++c) {
    for (int m = 0; m < num_landmarks; ++m) {
      const int i = c * num_landmarks + m;
      double* row0 = jacobians[0] + (2 * i) * num_dofs;
      double* row1 = row0 + num_dofs;
      if (scales_[i] == 0.0) {
        std::fill(row0, row1 + num_dofs, 0.0);
        continue;
      }
      const Eigen::Matrix<double, 2, 3>& jp = s.projection_jacobians[i];
      const auto jm = s.landmark_jacobians.middleRows<3>(3 * m);
      Eigen::Map<Eigen::RowVectorXd> r0(row0, num_dofs), r1(row1, num_dofs);
      int end = 0;  // the runs are sorted: zero the gaps between them
      for (const auto& [begin, size] : alignment_runs_) {
        std::fill(row0 + end, row0 + begin, 0.0);
        std::fill(row1 + end, row1 + begin, 0.0);
        r0.segment(begin, size) = jp(0, 0) * jm.row(0).segment(begin, size) +
                                  jp(0, 1) * jm.row(1).segment(begin, size) +
                                  jp(0, 2) * jm.row(2).segment(begin, size);
        r1.segment(begin, size) = jp(1, 0) * jm.row(0).segment(begin, size) +
                                  jp(1, 1) * jm.row(1).segment(begin, size) +
                                  jp(1, 2) * jm.row(2).segment(begin, size);
        end = begin + size;
      }
      std::fill(row0 + end, row0 + num_dofs, 0.0);
      std::fill(row1 + end, row1 + num_dofs, 0.0);
    }
  }
  return true;
}

}  // namespace deepcap
