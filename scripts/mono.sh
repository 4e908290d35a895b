#!/usr/bin/env bash
# Monocular capture end to end (the paper's Sec. 3.2-3.3 and Table 1): synth the train and test
# splits of a studio recipe -> train PoseNet with weak multi-view supervision (the CPU defaults)
# -> train DefNet with PoseNet frozen -> infer on the test split from one camera (PoseNet alone,
# with DefNet, each with and without smoothing) -> eval, printing the table with MVBL (all
# cameras), the true pose and the mean training pose beside it.
# Usage: scripts/mono.sh [ddc|bcn|bcn_heldout]   (default: ddc when ../shared is present, else bcn)
#   bcn: the recipe's splits, train on CMU 01_01 (jumps), test on 01_03 (climb, hang, swing): poses
#        the training never shows. bcn_heldout: 01_03 alone, split in time as DDC's recipe is
#        (train on its first 3400 frames, test on the 1110 after them).
# Every stage resumes when the script is started again (synth and train continue where they
# stopped); delete out/mono/<recipe> to start over. Extra train flags: MONO_TRAIN_FLAGS (PoseNet)
# and MONO_DEFNET_FLAGS (DefNet).
set -euo pipefail
cd "$(dirname "$0")/.."
ddc=../shared/data/ddc
recipe=${1:-$([ -f "$ddc/ddc.character" ] && echo ddc || echo bcn)}
case "$recipe" in
  ddc)  # the DDC actor's captured motion: train 0:800, test 800:1000 (25 fps)
    json=datasets/ddc_studio.json; train_frames=""; test_frames=""; train_split=(--split=train)
    [ -f "$ddc/ddc.character" ] || { echo "mono: $ddc/ddc.character not found" >&2; exit 1; } ;;
  bcn)  # BCN_Epileptic: train on CMU 01_01 (every 3rd frame at 120 fps), test on 01_03's first 33 s
    json=datasets/cmu_bcn_studio.json; train_frames="0:2751:3"; test_frames="0:4000:20"
    train_split=(--split=train) ;;
  bcn_heldout)  # BCN_Epileptic on 01_03: every 4th of frames 0:3400 to train, every 5th after
    json=datasets/cmu_bcn_studio.json; train_frames="0:3400:4"; test_frames="3400:4510:5"
    train_split=(--split=test) ;;
  *) echo "mono: expected ddc, bcn or bcn_heldout, found '$recipe'" >&2; exit 1 ;;
esac
scripts/setup.sh
bin=build/bin/deepcap
out=out/mono/$recipe
mkdir -p "$out"
start=$(date +%s)
stage() { echo "== mono ($recipe, $(( $(date +%s) - start )) s): $* =="; }

stage "synth the train split (all cameras)"
"$bin" synth --recipe="$json" "${train_split[@]}" ${train_frames:+--frames=$train_frames} \
  --out="$out/train"
stage "synth the test split"
"$bin" synth --recipe="$json" --split=test ${test_frames:+--frames=$test_frames} --out="$out/test"
stage "train PoseNet (CPU defaults; resumes)"
# shellcheck disable=SC2086
"$bin" train --net=posenet --dataset="$out/train" --out="$out/posenet" ${MONO_TRAIN_FLAGS:-}
stage "train DefNet, PoseNet frozen (CPU defaults; resumes)"
graph=()  # DDC: the original's 852-node graph, as MVBL uses it; else 500 nodes from the template
if [ "$recipe" = ddc ]; then
  "$bin" build-graph --character="$ddc/ddc.character" --graph_mesh="$ddc/ddc_graph.obj" \
    --out="$out/graph.json" > /dev/null
  graph=(--graph="$out/graph.json")
fi
# shellcheck disable=SC2086
"$bin" train --net=defnet --posenet="$out/posenet" --dataset="$out/train" "${graph[@]}" \
  --out="$out/defnet" ${MONO_DEFNET_FLAGS:-}
stage "infer from cam00 alone"
for smooth in 0 5; do
  suffix=""; [ "$smooth" = 0 ] || suffix=_smooth
  "$bin" infer --run="$out/posenet" --dataset="$out/test" --input_camera=cam00 --smooth=$smooth \
    --out="$out/pred$suffix"
  "$bin" infer --run="$out/posenet" --defnet="$out/defnet" --dataset="$out/test" \
    --input_camera=cam00 --smooth=$smooth --out="$out/pred_defnet$suffix"
done
stage "context rows: MVBL (all cameras; pose stage, and both stages), the true pose, the mean training pose"
"$bin" mvbl --dataset="$out/test" --stages=pose --out="$out/mvbl" > /dev/null
"$bin" mvbl --dataset="$out/test" "${graph[@]}" --out="$out/mvbl_full" > /dev/null
mkdir -p "$out/true_pose" "$out/mean_pose"
# sequence.json names the character relative to the sequence's folder.
character=$(python3 -c "import json,os,sys; print(os.path.join(os.path.dirname(sys.argv[1]),
  json.load(open(sys.argv[1]))['character']))" "$out/test/sequence.json")
"$bin" pose --character="$character" --motion="$out/test/gt/motion.motion" \
  --landmarks_out="$out/true_pose/landmarks3d.json" --meshes_out="$out/true_pose/meshes.meshes" \
  > /dev/null
"$bin" pose --character="$character" --motion="$out/test/gt/motion.motion" \
  --mean_pose_of="$out/train/gt/motion.motion" --landmarks_out="$out/mean_pose/landmarks3d.json" \
  --meshes_out="$out/mean_pose/meshes.meshes" > /dev/null
stage "eval (14 joints, every test frame, cam00's view for the surface)"
"$bin" eval --dataset="$out/test" --input_camera=cam00 --joints=14 --pose_every=1 \
  --surface_every=10 \
  --compare="$out/pred,$out/pred_smooth,$out/pred_defnet,$out/pred_defnet_smooth,$out/mvbl,$out/mvbl_full,$out/true_pose,$out/mean_pose" \
  --labels="PoseNet (cam00),PoseNet + smoothing (5),PoseNet + DefNet,PoseNet + DefNet + smoothing (5),MVBL pose stage (all cameras),MVBL (all cameras),true pose,mean training pose" \
  --out="$out/table.json" --plot="$out/pck.png"
echo "mono: $recipe done in $(( $(date +%s) - start )) s; outputs in $out/"
