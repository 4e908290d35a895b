#!/usr/bin/env bash
# Sets everything up, then runs the main job on the default data and prints its results.
# Default data: Debian's assimp-testmodels (BCN_Epileptic.X, a rigged, skinned human with its own
# animation); when ../shared is present the DDC character and its captured motion too.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
bin=build/bin/deepcap
out=out/demo
mkdir -p "$out"
bcn=/usr/share/assimp/models/X/BCN_Epileptic.X

echo "== deepcap info (BCN_Epileptic) =="
"$bin" info --character="$bcn"
echo "== deepcap pose (BCN_Epileptic, its own animation) =="
"$bin" pose --character="$bcn" --motion="$bcn" --frames=0:40:10 \
  --landmarks_out="$out/bcn_landmarks.json" --joints_out="$out/bcn_joints.json"
echo "== deepcap pose (CMU 01_01.bvh, its own skeleton) =="
"$bin" pose --motion=/usr/share/assimp/models/BVH/01_01.bvh --frames=0:2752:500 \
  --joints_out="$out/cmu_joints.json"

echo "== deepcap synth (cmu_bcn_studio: 60 test frames, every 10th of CMU 01_03's first 5 s; 14 cameras) =="
rm -rf "$out/cmu_bcn_test"
"$bin" synth --recipe=datasets/cmu_bcn_studio.json --split=test --frames=0:600:10 --out="$out/cmu_bcn_test"
seq="$out/cmu_bcn_test"
echo "== deepcap mvbl (pose and deformation stages) =="
"$bin" mvbl --dataset="$seq" --out="$out/mvbl"
echo "== deepcap eval: MVBL against the skinned-only surface of the true pose =="
mkdir -p "$out/skinned"
"$bin" pose --character="$bcn" --motion="$seq/gt/motion.motion" \
  --landmarks_out="$out/skinned/landmarks3d.json" --meshes_out="$out/skinned/meshes.meshes" > /dev/null
"$bin" eval --dataset="$seq" --compare="$out/mvbl,$out/skinned" --labels=MVBL,true-pose-skinned \
  --pose_every=1 --surface_every=5
echo "== deepcap render: the MVBL mesh over cam00 beside the camera at right angles =="
"$bin" render --dataset="$seq" --prediction="$out/mvbl" --camera=cam00 --height=360 \
  --out="$out/mvbl.mp4"

ddc=../shared/data/ddc
if [ -f "$ddc/ddc.character" ]; then
  echo "== deepcap info (DDC) =="
  "$bin" info --character="$ddc/ddc.character"
  echo "== deepcap pose (DDC, poseAngles.motion) =="
  "$bin" pose --character="$ddc/ddc.character" --motion="$ddc/skeletoolToGTPose/poseAngles.motion" \
    --frames=0:1000:100 --landmarks_out="$out/ddc_landmarks.json" --markers_out="$out/ddc_markers.json"
  echo "== DDC: synth (ddc_studio, every 10th test frame: 800:1000:10) -> mvbl (the original's 852-node graph) -> eval =="
  rm -rf "$out/ddc_test"
  "$bin" synth --recipe=datasets/ddc_studio.json --split=test --frames=800:1000:10 \
    --out="$out/ddc_test"
  # The recipe's graph mesh is the sequence's graph (sequence.json "graph"): mvbl takes it.
  "$bin" mvbl --dataset="$out/ddc_test" --out="$out/ddc_mvbl"
  mkdir -p "$out/ddc_skinned"
  "$bin" pose --character="$ddc/ddc.character" --motion="$out/ddc_test/gt/motion.motion" \
    --landmarks_out="$out/ddc_skinned/landmarks3d.json" \
    --meshes_out="$out/ddc_skinned/meshes.meshes" > /dev/null
  "$bin" eval --dataset="$out/ddc_test" --compare="$out/ddc_mvbl,$out/ddc_skinned" \
    --labels=MVBL,true-pose-skinned --pose_every=1 --surface_every=1
fi
echo "demo: outputs in $out/"
