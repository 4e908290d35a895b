#include "synth/synthesizer.h"

#include <atomic>
#include <chrono>
#include <filesystem>
#include <mutex>
#include <random>
#include <thread>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/frame_selection.h"
#include "core/stopwatch.h"
#include "io/bvh.h"
#include "io/character_io.h"
#include "io/deformation_io.h"
#include "io/graph_io.h"
#include "io/image_file.h"
#include "io/mesh_io.h"
#include "io/openpose.h"
#include "io/points_json.h"
#include "io/retarget.h"
#include "io/sequence.h"
#include "io/skeletool_calibration.h"
#include "io/skeletool_meshes.h"
#include "io/skeletool_motion.h"
#include "layers/deformation_layer.h"
#include "model/kinematics.h"
#include "model/landmarks.h"
#include "model/studio_rig.h"
#include "render/mask_iou.h"
#include "render/rasterizer.h"
#include "synth/background.h"
#include "synth/pose_augmentation.h"
#include "synth/secondary_motion.h"

namespace deepcap {
namespace {

namespace fs = std::filesystem;

std::string Lowercase(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

// A .motion, or a .bvh retargeted with `retarget_map` (empty: the shipped map its joint names
// call for; `map_used` names it).
Motion LoadMotion(const std::string& path, const Character& character,
                  const std::string& retarget_map, std::string* map_used) {
  const std::string ext = Lowercase(fs::path(path).extension().string());
  if (ext == ".bvh") return RetargetBvhFile(path, character, retarget_map, map_used);
  return ReadSkeletoolMotion(path, character.skeleton.NumDofs());
}

// Per-part colours for characters without a texture: one hue per dominant skin bone. In front of
// a green screen people wear no green: `avoid_green` leaves out the hues from yellow-green to
// cyan-green.
std::vector<Eigen::Vector3f> PartColours(const Character& character, bool avoid_green) {
  std::vector<Eigen::Vector3f> colours(character.mesh.NumVertices());
  for (int i = 0; i < character.mesh.NumVertices(); ++i) {
    int best = character.skin.vertex_begin[i];
    for (int e = best; e < character.skin.vertex_begin[i + 1]; ++e)
      if (character.skin.influence_weight[e] > character.skin.influence_weight[best]) best = e;
    const int bone =
        character.skin.influence_bone.empty() ? 0 : character.skin.influence_bone[best];
    float hue = std::fmod(bone * 0.618034f, 1.0f) * 6.0f;
    if (avoid_green) {
      constexpr float kFrom = 1.2f, kTo = 3.0f;  // the green band, in sixths of the hue circle
      hue *= (6.0f - (kTo - kFrom)) / 6.0f;
      if (hue >= kFrom) hue += kTo - kFrom;
    }
    const float x = 1.0f - std::abs(std::fmod(hue, 2.0f) - 1.0f);
    Eigen::Vector3f rgb = hue < 1   ? Eigen::Vector3f(1, x, 0)
                          : hue < 2 ? Eigen::Vector3f(x, 1, 0)
                          : hue < 3 ? Eigen::Vector3f(0, 1, x)
                          : hue < 4 ? Eigen::Vector3f(0, x, 1)
                          : hue < 5 ? Eigen::Vector3f(x, 0, 1)
                                    : Eigen::Vector3f(1, 0, x);
    colours[i] = 0.35f * Eigen::Vector3f::Ones() + 0.6f * rgb;
  }
  return colours;
}

struct Scene {
  SynthRecipe recipe;
  Character character;
  EmbeddedGraph graph;
  Motion motion;
  std::vector<int> frames;
  Rig rig;
  std::map<int, NodeDeformation> deformation;  // per selected frame, A = 0
  cv::Mat texture;
  std::vector<Eigen::Vector3f> part_colours;
  std::vector<std::string> backgrounds;     // photos
  std::vector<cv::Mat> camera_backgrounds;  // per camera: its photo (per_camera) or green screen
  Eigen::Vector3d light_in_world;
  uint32_t seed = 0;
};

cv::Mat ReadPhoto(const std::string& file, const Camera& camera) {
  cv::Mat image = cv::imread(file, cv::IMREAD_COLOR);
  if (image.empty()) throw Error(file + ": cannot read background image");
  cv::resize(image, image, cv::Size(camera.width, camera.height));
  return image;
}

// The background of a camera and frame: flat green, a photo of the folder (per frame, or the
// camera's own), or the camera's green screen with this frame's noise from `rng`.
cv::Mat Background(const Scene& scene, const Camera& camera, int frame, int c, std::mt19937* rng) {
  const BackgroundOptions& b = scene.recipe.background;
  switch (b.kind) {
    case BackgroundOptions::Kind::kFlatGreen:
      return cv::Mat(camera.height, camera.width, CV_8UC3, cv::Scalar(64, 177, 0));
    case BackgroundOptions::Kind::kGreenScreen:
      return NoisyGreenScreen(b.screen, scene.camera_backgrounds[c], rng);
    case BackgroundOptions::Kind::kPhotos:
      if (b.per_camera) return scene.camera_backgrounds[c].clone();
      return ReadPhoto(scene.backgrounds[(frame * 31 + c * 7) % scene.backgrounds.size()], camera);
  }
  return cv::Mat();
}

// Draws of the background's per-frame noise (a stream of its own, so the detections and the
// camera response stay those of the same recipe without it); frame -1 is the clean plate's.
std::mt19937 BackgroundRng(uint32_t seed, int frame, int c) {
  return std::mt19937(seed * 40503u + static_cast<uint32_t>(frame + 1) * 2654435769u +
                      static_cast<uint32_t>(c) * 97u);
}

void RenderFrame(const Scene& scene, const DeformationLayer& layer, const std::string& out,
                 int frame, Rasterizer* rasterizer, RasterBuffers* buffers,
                 DeformationOutput<double>* deformed) {
  const Character& character = scene.character;
  std::vector<RigidTransformd> world_from_joint;
  ComputeWorldFromJoint(character.skeleton, scene.motion.frames[frame].data(), &world_from_joint);
  const NodeDeformation& d = scene.deformation.at(frame);
  layer.Evaluate(world_from_joint, d.euler.data(), d.translation.data(), nullptr, false, deformed);
  std::vector<Eigen::Vector3d> landmarks;
  LandmarkPositions(character.skeleton, character.landmarks, world_from_joint, &landmarks);
  const std::vector<std::pair<int, int>> pairs = LeftRightPairs(character.landmarks);
  char name[64];
  for (int c = 0; c < scene.rig.Size(); ++c) {
    const Camera& camera = scene.rig.cameras[c];
    std::mt19937 rng(scene.seed * 1000003u + static_cast<uint32_t>(frame) * 7919u +
                     static_cast<uint32_t>(c));
    Shading shading;
    shading.light_direction_in_camera =
        -(camera.cam_from_world.rotation * scene.light_in_world).normalized();
    shading.ambient = scene.recipe.appearance.ambient;
    shading.diffuse = scene.recipe.appearance.diffuse;
    shading.texture = scene.texture;
    shading.vertex_rgb = scene.part_colours;
    RasterOutputs what;
    what.colour = true;
    rasterizer->Render(camera, character.mesh, deformed->vertices, what, &shading, buffers);
    std::mt19937 background_rng = BackgroundRng(scene.seed, frame, c);
    cv::Mat image = Background(scene, camera, frame, c, &background_rng);
    buffers->colour.copyTo(image, buffers->coverage);
    if (scene.recipe.background.kind == BackgroundOptions::Kind::kGreenScreen) {
      ApplyGreenSpill(scene.recipe.background.screen, buffers->coverage,
                      scene.camera_backgrounds[c], &image);
    }
    // The camera response draws from its own stream: detections stay those of the same recipe
    // without it.
    std::mt19937 response_rng(scene.seed * 2654435761u + static_cast<uint32_t>(frame) * 31u +
                              static_cast<uint32_t>(c));
    ApplyCameraResponse(scene.recipe.appearance, &response_rng, &image);
    const std::string cam = camera.name;
    std::snprintf(name, sizeof(name), "%06d", frame);
    WriteImageAtomically(out + "/images/" + cam + "/" + name + ".jpg", image,
                         {cv::IMWRITE_JPEG_QUALITY, scene.recipe.jpeg_quality});
    WriteImageAtomically(out + "/masks/" + cam + "/" + name + ".png", buffers->coverage, {});

    // Detections: projection + noise, misses when occluded or at random, left/right swaps.
    std::normal_distribution<double> noise(0.0, scene.recipe.keypoint_noise_px);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    std::vector<Eigen::Vector3d> detected(landmarks.size(), Eigen::Vector3d::Zero());
    for (size_t m = 0; m < landmarks.size(); ++m) {
      const Eigen::Vector2d p = camera.Project(landmarks[m]);
      const double nx = noise(rng), ny = noise(rng), confidence = 0.55 + 0.4 * unit(rng);
      const bool random_miss = unit(rng) < scene.recipe.keypoint_miss_rate;
      const int px = static_cast<int>(std::lround(p.x())),
                py = static_cast<int>(std::lround(p.y()));
      if (px < 0 || py < 0 || px >= camera.width || py >= camera.height || random_miss) continue;
      const float surface = buffers->depth.at<float>(py, px);
      if (std::isfinite(surface) &&
          camera.Depth(landmarks[m]) - surface > scene.recipe.occlusion_tolerance_mm)
        continue;  // hidden behind another part of the body
      detected[m] = Eigen::Vector3d(p.x() + nx, p.y() + ny, confidence);
    }
    for (const auto& [l, r] : pairs) {
      if (unit(rng) < scene.recipe.keypoint_swap_rate) std::swap(detected[l], detected[r]);
    }
    PersonKeypoints person;
    person.keypoints.assign(kBody25Count, Eigen::Vector3d::Zero());
    for (size_t m = 0; m < landmarks.size(); ++m) {
      const int index = character.landmarks.landmarks[m].openpose_index;
      if (index >= 0) person.keypoints[index] = detected[m];
    }
    WriteOpenPoseJson(out + "/keypoints/" + cam + "/" + name + "_keypoints.json", {person});
  }
}

}  // namespace

std::string CleanPlatePath(const std::string& sequence_dir, const std::string& camera) {
  return sequence_dir + "/clean_plates/" + camera + ".png";
}

SynthStats RunSynth(const SynthOptions& options, std::ostream* progress) {
  if (options.out.empty()) throw Error("--out: expected the sequence folder");
  Scene scene;
  scene.recipe = ReadSynthRecipe(options.recipe);
  SynthRecipe& recipe = scene.recipe;
  if (!options.character.empty()) recipe.character = options.character;
  if (options.cameras > 0) recipe.cameras = options.cameras;
  if (options.seed >= 0) recipe.seed = static_cast<uint32_t>(options.seed);
  scene.seed = recipe.seed;
  if (!recipe.motions.count(options.split))
    throw Error(recipe.path + ": no split '" + options.split + "'");
  const std::string motion_path =
      options.motion.empty() ? recipe.motions[options.split] : options.motion;

  CharacterOptions character_options;
  character_options.landmarks_path = recipe.landmarks;
  scene.character = LoadCharacter(recipe.character, character_options);
  Character& character = scene.character;
  if (character.landmarks.Size() == 0)
    throw Error(recipe.character +
                ": the synthetic studio needs a landmark file for the character");
  if (character.vertex_rigidity.empty())
    character.vertex_rigidity.assign(character.mesh.NumVertices(), recipe.default_rigidity);
  const std::vector<Eigen::Vector3d> rest_landmarks = LandmarkRestPositions(character);
  scene.graph =
      recipe.graph_mesh.empty()
          ? BuildEmbeddedGraphFromTemplate(character.mesh, recipe.graph_nodes,
                                           character.vertex_rigidity, recipe.seed, rest_landmarks)
          : BuildEmbeddedGraphFromGraphMesh(character.mesh, ReadMesh(recipe.graph_mesh),
                                            character.vertex_rigidity, rest_landmarks);
  std::string map_used;
  scene.motion = LoadMotion(
      motion_path, character,
      options.retarget_map.empty() ? recipe.retarget_map : options.retarget_map, &map_used);
  if (scene.motion.fps <= 0) scene.motion.fps = 25.0;
  scene.frames =
      ParseFrameSelection(options.frames.empty() ? recipe.frames[options.split] : options.frames,
                          scene.motion.NumFrames());
  const int motion_frames = scene.motion.NumFrames();
  PoseAugmentationOptions augmentation = recipe.pose_augmentation[options.split];
  if (options.pose_copies >= 0) augmentation.copies = options.pose_copies;
  augmentation.seed = recipe.seed;
  scene.frames = AugmentPoses(character.skeleton, augmentation, scene.frames, &scene.motion);
  const DeformationLayer layer(character, scene.graph);

  // Secondary motion from the motion's first frame, so a frame's deformation does not depend on
  // which frames are selected.
  SecondaryMotionOptions secondary = recipe.secondary;
  secondary.seed = recipe.seed;
  SecondaryMotion simulation(scene.graph, secondary, scene.motion.fps);
  DeformationOutput<double> skinned;
  std::vector<RigidTransformd> world_from_joint;
  std::vector<double> node_translation;
  Eigen::AlignedBox3d volume;
  const int last = scene.frames.back();
  for (int f = 0, next = 0; f <= last; ++f) {
    if (f > 0 && f % motion_frames == 0) simulation.Reset();  // an augmented copy starts
    ComputeWorldFromJoint(character.skeleton, scene.motion.frames[f].data(), &world_from_joint);
    layer.Evaluate(world_from_joint, nullptr, nullptr, nullptr, false, &skinned);
    simulation.Step(skinned.nodes, skinned.node_skinning, &node_translation);
    if (next < static_cast<int>(scene.frames.size()) && scene.frames[next] == f) {
      NodeDeformation d;
      d.euler = Eigen::VectorXd::Zero(3 * scene.graph.NumNodes());
      d.translation =
          Eigen::Map<const Eigen::VectorXd>(node_translation.data(), node_translation.size());
      scene.deformation[f] = d;
      for (const Eigen::Vector3d& v : skinned.vertices) volume.extend(v);
      ++next;
    }
  }

  // The studio: the rig of the recipe, or a generated one around the capture volume.
  if (!recipe.calibration.empty()) {
    scene.rig = ReadSkeletoolCalibration(recipe.calibration);
  } else {
    StudioRigOptions rig;
    rig.num_cameras = recipe.cameras;
    rig.target_in_world = volume.center();
    const double extent = 0.5 * std::hypot(volume.sizes().x(), volume.sizes().z());
    rig.radius_mm = std::max(recipe.ring_radius_mm, 2.5 * extent + 1500.0);
    // Ring heights are above the floor, the lowest point of the body over the sequence.
    rig.low_height_mm = volume.min().y() + recipe.low_height_mm;
    rig.high_height_mm = volume.min().y() + recipe.high_height_mm;
    rig.fx = rig.fy = recipe.focal_px;
    scene.rig = MakeStudioRig(rig);
  }
  std::mt19937 light_rng(recipe.seed);
  std::uniform_real_distribution<double> angle(-0.6, 0.6);
  scene.light_in_world =
      Eigen::Vector3d(std::sin(angle(light_rng)), -1.0, std::sin(angle(light_rng))).normalized();
  if (recipe.appearance.light_in_world) scene.light_in_world = *recipe.appearance.light_in_world;
  if (!character.mesh.texture_path.empty() && fs::exists(character.mesh.texture_path)) {
    scene.texture = cv::imread(character.mesh.texture_path, cv::IMREAD_COLOR);
  } else {
    scene.part_colours =
        PartColours(character, recipe.background.kind == BackgroundOptions::Kind::kGreenScreen);
  }
  const BackgroundOptions& background = recipe.background;
  if (background.kind == BackgroundOptions::Kind::kPhotos) {
    std::error_code error;
    for (const auto& entry : fs::directory_iterator(background.folder, error))
      scene.backgrounds.push_back(entry.path().string());
    std::sort(scene.backgrounds.begin(), scene.backgrounds.end());
    if (scene.backgrounds.empty())
      throw Error(recipe.path + ": \"background\": expected images in " + background.folder);
  }
  for (int c = 0; c < scene.rig.Size(); ++c) {
    const Camera& camera = scene.rig.cameras[c];
    if (background.kind == BackgroundOptions::Kind::kGreenScreen) {
      scene.camera_backgrounds.push_back(RenderGreenScreen(background.screen, camera.width,
                                                           camera.height, recipe.seed * 131u + c));
    } else if (background.kind == BackgroundOptions::Kind::kPhotos && background.per_camera) {
      scene.camera_backgrounds.push_back(
          ReadPhoto(scene.backgrounds[(c * 7) % scene.backgrounds.size()], camera));
    }
  }

  // Layout and ground truth (deterministic, so rewriting them on resume gives the same bytes).
  SequenceInfo info;
  info.character = fs::absolute(recipe.character).lexically_normal().string();
  info.landmarks = character_options.landmarks_path.empty() ? DefaultLandmarksPath(recipe.character)
                                                            : recipe.landmarks;
  info.fps = scene.motion.fps;
  info.frames = scene.frames;
  for (const Camera& camera : scene.rig.cameras) info.cameras.push_back(camera.name);
  info.units = "mm";
  info.recipe = recipe.json;
  info.seed = recipe.seed;
  // A graph of the character's own (the recipe's graph mesh, as DDC's) is named in the sequence,
  // so mvbl fits with it by default. A graph built for the simulation from `graph_nodes` is not:
  // on cmu_bcn_studio, MVBL with that 150-node graph reaches AMVIoU 92.5 against 96.3 with its
  // default 500 nodes.
  if (!recipe.graph_mesh.empty()) {
    std::filesystem::create_directories(options.out);
    const std::string graph_path = options.out + "/graph.json";
    WriteEmbeddedGraph(graph_path, scene.graph);
    info.graph = fs::absolute(graph_path).lexically_normal().string();
  }
  CreateSequenceLayout(options.out, info, scene.rig, /*with_ground_truth=*/true);
  fs::create_directories(options.out + "/.synth");  // per-frame completion markers
  Motion gt_motion;
  DeformationSequence gt_deformation;
  gt_deformation.num_nodes = scene.graph.NumNodes();
  MeshSequence gt_meshes;
  FramePoints gt_landmarks;
  std::vector<Eigen::Vector3d> points;
  for (int f : scene.frames) {
    gt_motion.frame_ids.push_back(f);
    gt_motion.frames.push_back(scene.motion.frames[f]);
    gt_deformation.frames[f] = scene.deformation[f];
    ComputeWorldFromJoint(character.skeleton, scene.motion.frames[f].data(), &world_from_joint);
    LandmarkPositions(character.skeleton, character.landmarks, world_from_joint, &points);
    NamedPoints& named = gt_landmarks[f];
    for (int m = 0; m < character.landmarks.Size(); ++m)
      named.emplace_back(character.landmarks.landmarks[m].name, points[m]);
    layer.Evaluate(world_from_joint, scene.deformation[f].euler.data(),
                   scene.deformation[f].translation.data(), nullptr, false, &skinned);
    gt_meshes.frame_ids.push_back(f);
    gt_meshes.frames.push_back(skinned.vertices);
  }
  gt_motion.fps = scene.motion.fps;
  WriteSkeletoolMotion(options.out + "/gt/motion.motion", gt_motion);
  WriteDeformation(options.out + "/gt/deformation.json", gt_deformation);
  WriteSkeletoolMeshes(options.out + "/gt/meshes.meshes", gt_meshes);
  WriteFramePoints(options.out + "/gt/landmarks3d.json", gt_landmarks);
  if (background.IsStatic()) {
    // Clean plates: each static camera's background alone, through the same camera response.
    fs::create_directories(options.out + "/clean_plates");
    for (int c = 0; c < scene.rig.Size(); ++c) {
      const Camera& camera = scene.rig.cameras[c];
      std::mt19937 rng = BackgroundRng(scene.seed, -1, c);
      cv::Mat plate = Background(scene, camera, -1, c, &rng);
      std::mt19937 response_rng(scene.seed * 2654435761u + 977u * static_cast<uint32_t>(c) + 1u);
      ApplyCameraResponse(recipe.appearance, &response_rng, &plate);
      WriteImageAtomically(CleanPlatePath(options.out, camera.name), plate, {});
    }
  }

  // Render the frames not finished yet, in parallel.
  SynthStats stats;
  stats.frames = static_cast<int>(scene.frames.size());
  stats.retarget_map = map_used;
  std::vector<int> todo;
  for (int f : scene.frames) {
    if (fs::exists(options.out + "/.synth/" + std::to_string(f) + ".done")) {
      ++stats.frames_skipped;
    } else {
      todo.push_back(f);
    }
  }
  if (options.stop_after_frames >= 0 && static_cast<int>(todo.size()) > options.stop_after_frames)
    todo.resize(options.stop_after_frames);
  const int threads =
      std::max(1, options.threads > 0 ? options.threads
                                      : static_cast<int>(std::thread::hardware_concurrency()));
  std::atomic<int> next{0}, done{0};
  std::mutex mutex;
  std::exception_ptr failure;
  const auto start = std::chrono::steady_clock::now();
  auto elapsed = [&] { return SecondsSince(start); };
  double last_report = -1;
  auto worker = [&] {
    Rasterizer rasterizer;
    RasterBuffers buffers;
    DeformationOutput<double> deformed;
    while (true) {
      const int index = next++;
      if (index >= static_cast<int>(todo.size())) return;
      {
        std::lock_guard<std::mutex> lock(mutex);
        if (failure) return;
      }
      try {
        RenderFrame(scene, layer, options.out, todo[index], &rasterizer, &buffers, &deformed);
        WriteStringAtomically(options.out + "/.synth/" + std::to_string(todo[index]) + ".done", "");
      } catch (...) {
        std::lock_guard<std::mutex> lock(mutex);
        failure = std::current_exception();
        return;
      }
      const int finished = ++done;
      std::lock_guard<std::mutex> lock(mutex);
      const double t = elapsed();
      if (progress && (t - last_report > 2.0 || finished == static_cast<int>(todo.size()))) {
        last_report = t;
        const double rate = finished / std::max(t, 1e-9);
        const double eta = (todo.size() - finished) / std::max(rate, 1e-9);
        *progress << "synth: " << finished << "/" << todo.size() << " frames, "
                  << static_cast<int>(rate * scene.rig.Size() * 10) / 10.0
                  << " camera-frames/s, ETA " << static_cast<int>(eta) << " s\n"
                  << std::flush;
      }
    }
  };
  std::vector<std::thread> pool;
  for (int t = 0; t < threads; ++t) pool.emplace_back(worker);
  for (std::thread& t : pool) t.join();
  if (failure) std::rethrow_exception(failure);
  stats.seconds = elapsed();
  stats.frames_rendered = done;
  stats.camera_frames = done * scene.rig.Size();

  // How much the skinned-only surface misses at the middle frame.
  const int middle = scene.frames[scene.frames.size() / 2];
  ComputeWorldFromJoint(character.skeleton, scene.motion.frames[middle].data(), &world_from_joint);
  DeformationOutput<double> truth;
  layer.Evaluate(world_from_joint, scene.deformation[middle].euler.data(),
                 scene.deformation[middle].translation.data(), nullptr, false, &truth);
  layer.Evaluate(world_from_joint, nullptr, nullptr, nullptr, false, &skinned);
  Rasterizer rasterizer;
  double loss = 0;
  for (const Camera& camera : scene.rig.cameras) {
    std::vector<Eigen::Vector2d> a, b;
    ProjectPoints(camera, truth.vertices, &a);
    ProjectPoints(camera, skinned.vertices, &b);
    cv::Mat ca, cb;
    rasterizer.RenderCoverage(camera, character.mesh.faces, a, &ca);
    rasterizer.RenderCoverage(camera, character.mesh.faces, b, &cb);
    loss += 100.0 - MaskIoU(ca, cb);
  }
  stats.skinned_iou_loss_percent = loss / scene.rig.Size();
  return stats;
}

}  // namespace deepcap
