// A DDC frame for the loss tests: the character, its 852-node graph from the graph mesh, frame
// 500 of its captured motion and the 14-camera ring of synthetic_rig.h aimed at the posed body,
// loaded once; and the observations (masks, detections) of a model state.
#pragma once

#include <filesystem>
#include <memory>

#include "io/character_io.h"
#include "io/mesh_io.h"
#include "io/skeletool_motion.h"
#include "losses/frame_state.h"
#include "losses/observations.h"
#include "render/rasterizer.h"
#include "synthetic_rig.h"
#include "test_data.h"

namespace deepcap::testing {

struct DdcFrameScene {
  std::unique_ptr<Character> character;
  std::unique_ptr<EmbeddedGraph> graph;
  Eigen::VectorXd pose;
  std::unique_ptr<Rig> rig;

  // Null when the shared data is absent.
  static const DdcFrameScene* Get() {
    static const std::unique_ptr<DdcFrameScene> scene = Load();
    return scene.get();
  }

  // Observations of `truth` (updated here) in every camera: the coverage masks' distance fields
  // and the landmarks' projections (confidence 0.9), both shifted by `shift_px` along x.
  FrameObservations Observe(FrameState* truth, double shift_px = 0.0) const {
    truth->Update();
    FrameObservations observations;
    Rasterizer rasterizer;
    for (int c = 0; c < rig->Size(); ++c) {
      std::vector<Eigen::Vector2d> projected = truth->projected(c);
      for (Eigen::Vector2d& p : projected) p.x() += shift_px;
      cv::Mat coverage;
      rasterizer.RenderCoverage(rig->cameras[c], character->mesh.faces, projected, &coverage);
      observations.distance_fields.emplace_back(coverage);
      std::vector<Eigen::Vector3d> keypoints;
      for (const Eigen::Vector3d& l : truth->landmarks_in_world()) {
        const Eigen::Vector2d p = rig->cameras[c].Project(l);
        keypoints.emplace_back(p.x() + shift_px, p.y(), 0.9);
      }
      observations.keypoints.push_back(keypoints);
    }
    return observations;
  }

 private:
  static std::unique_ptr<DdcFrameScene> Load() {
    if (!std::filesystem::exists(DdcPath("ddc.character"))) return nullptr;
    auto scene = std::make_unique<DdcFrameScene>();
    scene->character = std::make_unique<Character>(LoadCharacter(DdcPath("ddc.character")));
    const Character& character = *scene->character;
    scene->graph = std::make_unique<EmbeddedGraph>(BuildEmbeddedGraphFromGraphMesh(
        character.mesh, ReadObj(DdcPath("ddc_graph.obj")), character.vertex_rigidity,
        LandmarkRestPositions(character)));
    const Motion motion = ReadSkeletoolMotion(DdcPath("skeletoolToGTPose/poseAngles.motion"),
                                              character.skeleton.NumDofs());
    scene->pose = motion.frames[500];
    FrameState probe(character, scene->graph.get(), Rig());
    probe.parameters().dofs() = scene->pose;
    probe.Update();
    Eigen::Vector3d centre = Eigen::Vector3d::Zero();
    for (const Eigen::Vector3d& v : probe.vertices_in_world()) centre += v;
    scene->rig = std::make_unique<Rig>(MakeRingRig(centre / probe.vertices_in_world().size()));
    return scene;
  }
};

}  // namespace deepcap::testing
