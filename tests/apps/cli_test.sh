#!/usr/bin/env bash
# End-to-end checks of the deepcap program: outputs of info/pose/build-graph on the real
# characters and one-line errors with non-zero exits on bad input.
# Usage: cli_test.sh BIN SHARED_DIR ASSIMP_MODELS
set -u
bin=$1 shared=$2 models=$3
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
. "$(dirname "$0")/check_lib.sh"
skipped=0
fails_with() {  # fails_with PATTERN CMD...: non-zero exit and a single stderr line matching PATTERN
  local pattern=$1
  shift
  "$@" > /dev/null 2> "$tmp/err" && return 1
  [ "$(wc -l < "$tmp/err")" -eq 1 ] && grep -q -E -e "$pattern" "$tmp/err"
}
json_value() { python3 -c "import json,sys; print(json.load(open(sys.argv[1]))$2)" "$1"; }

ddc=$shared/data/ddc
if [ -f "$ddc/ddc.character" ]; then
  "$bin" info --character="$ddc/ddc.character" > "$tmp/info.json"
  check "info vertices" [ "$(json_value "$tmp/info.json" "['vertices']")" = 5514 ]
  check "info joints" [ "$(json_value "$tmp/info.json" "['joints']")" = 173 ]
  check "info dofs" [ "$(json_value "$tmp/info.json" "['dofs']")" = 107 ]
  check "info markers" [ "$(json_value "$tmp/info.json" "['markers']")" = 97 ]
  check "info landmarks" [ "$(json_value "$tmp/info.json" "['landmarks']")" = 21 ]
  "$bin" pose --character="$ddc/ddc.character" --motion="$ddc/skeletoolToGTPose/poseAngles.motion" \
    --frames=0:30:10 --landmarks_out="$tmp/l.json" --markers_out="$tmp/m.json" \
    --joints_out="$tmp/j.json" > /dev/null
  check "pose frames" [ "$(json_value "$tmp/l.json" ".keys().__len__()")" = 3 ]
  check "pose landmarks per frame" [ "$(json_value "$tmp/l.json" "['20'].__len__()")" = 21 ]
  check "pose markers per frame" [ "$(json_value "$tmp/m.json" "['10'].__len__()")" = 97 ]
  "$bin" pose --character="$ddc/ddc.character" --motion="$ddc/skeletoolToGTPose/poseAngles.motion" \
    --frames=0:30:10 --mean_pose_of="$ddc/skeletoolToGTPose/poseAngles.motion" \
    --joints_out="$tmp/jm.json" > /dev/null
  check "mean pose keeps the root" python3 -c "import json,sys; a,b=(json.load(open(f)) for f in sys.argv[1:])
sys.exit(not all(abs(x-y)<1e-6 for f in a for x,y in zip(a[f]['GlobalScale'],b[f]['GlobalScale'])))" \
    "$tmp/j.json" "$tmp/jm.json"
  check "mean pose moves the limbs" python3 -c "import json,sys; a,b=(json.load(open(f)) for f in sys.argv[1:])
sys.exit(not max(abs(x-y) for x,y in zip(a['20']['LeftHand_rx'],b['20']['LeftHand_rx']))>10)" \
    "$tmp/j.json" "$tmp/jm.json"
  check "bad frames" fails_with "frames '0:5000'" "$bin" pose --character="$ddc/ddc.character" \
    --motion="$ddc/skeletoolToGTPose/poseAngles.motion" --frames=0:5000 --joints_out="$tmp/x.json"
  check "no half-written output" [ ! -e "$tmp/x.json" ]
  check "motion with the wrong dof count" fails_with "ddc.skeleton|expected 107" "$bin" pose \
    --character="$ddc/ddc.character" --motion="$ddc/ddc.skeleton"
  "$bin" build-graph --character="$ddc/ddc.character" --graph_mesh="$ddc/ddc_graph.obj" \
    --out="$tmp/ddc.graph.json" > "$tmp/graph.json"
  check "graph nodes" [ "$(json_value "$tmp/graph.json" "['nodes']")" = 852 ]
  check "graph unconnected" [ "$(json_value "$tmp/graph.json" "['unconnected_vertices']")" = 0 ]
  python3 -c "import json; print(json.dumps({'format': 'deepcap deformation v1', 'nodes': 852,
    'frames': {'10': {'T': [5.0] * 3 * 852}}}))" > "$tmp/deformation.json"
  "$bin" pose --character="$ddc/ddc.character" --motion="$ddc/skeletoolToGTPose/poseAngles.motion" \
    --frames=0,10 --graph="$tmp/ddc.graph.json" --deformation="$tmp/deformation.json" \
    --mesh_out="$tmp/meshes" --meshes_out="$tmp/all.meshes" > /dev/null
  check "mesh per frame" [ -f "$tmp/meshes/000000.obj" ] && [ -f "$tmp/meshes/000010.obj" ]
  check "obj keeps uvs" [ "$(grep -c '^vt ' "$tmp/meshes/000010.obj")" = 5964 ]
  check "meshes file" [ "$(grep -c . "$tmp/all.meshes")" = 3 ]
  check "deformation needs graph" fails_with "--graph" "$bin" pose --character="$ddc/ddc.character" \
    --motion="$ddc/ddc.motion" --deformation="$tmp/deformation.json" --mesh_out="$tmp/m2"
else
  echo "skipping DDC checks: $ddc not found"
  skipped=$((skipped + 1))
fi

bcn=$models/X/BCN_Epileptic.X
if [ -f "$bcn" ]; then
  "$bin" info --character="$bcn" > "$tmp/bcn.json"
  check "bcn skin bones" [ "$(json_value "$tmp/bcn.json" "['skin_bones']")" = 54 ]
  check "bcn landmarks" [ "$(json_value "$tmp/bcn.json" "['landmarks']")" = 21 ]
  "$bin" pose --character="$bcn" --motion="$bcn" --frames=0,50 --landmarks_out="$tmp/bl.json" > /dev/null
  check "bcn pose" [ "$(json_value "$tmp/bl.json" "['50'].__len__()")" = 21 ]
  if [ -f "$models/BVH/Boxing_Toes.bvh" ]; then
    "$bin" pose --character="$bcn" --motion="$models/BVH/Boxing_Toes.bvh" --frames=0:30:10 \
      --landmarks_out="$tmp/box.json" > /dev/null 2> "$tmp/box.err"
    check "pose retargets a BVH" [ "$(json_value "$tmp/box.json" ".keys().__len__()")" = 3 ]
    check "pose names the map" grep -q "vicon_to_bcn_epileptic" "$tmp/box.err"
  fi
fi
bvh=$models/BVH/01_01.bvh
if [ -f "$bvh" ]; then
  "$bin" pose --motion="$bvh" --frames=0:2752:1000 --joints_out="$tmp/cmu.json" > /dev/null
  check "bvh pose" [ "$(json_value "$tmp/cmu.json" ".keys().__len__()")" = 3 ]
fi

if [ -f "$bcn" ] && [ -f "$bvh" ]; then
  here=$(cd "$(dirname "$0")/../.." && pwd)
  "$bin" synth --recipe="$here/datasets/cmu_bcn_studio.json" --frames=0:3 --cameras=2 \
    --out="$tmp/seq" > "$tmp/synth.json" 2> /dev/null
  check "synth frames" [ "$(json_value "$tmp/synth.json" "['camera_frames']")" = 6 ]
  check "synth layout" [ -f "$tmp/seq/images/cam01/000002.jpg" ] && [ -f "$tmp/seq/gt/landmarks3d.json" ]
  "$bin" mvbl --dataset="$tmp/seq" --stages=pose --shard=0/2 --out="$tmp/m0" > /dev/null 2>&1
  "$bin" mvbl --dataset="$tmp/seq" --stages=pose --shard=1/2 --out="$tmp/m1" > /dev/null 2>&1
  "$bin" merge --inputs="$tmp/m0,$tmp/m1" --out="$tmp/m" > /dev/null
  check "mvbl shards" [ "$(grep -c . "$tmp/m0/motion.motion")" = 2 ] && [ "$(grep -c . "$tmp/m1/motion.motion")" = 3 ]
  check "merge joins shards" [ "$(json_value "$tmp/m/landmarks3d.json" ".keys().__len__()")" = 3 ]
  "$bin" check-labels --dataset="$tmp/seq" --out="$tmp/labels.json" > "$tmp/labels.txt"
  check "check-labels report" [ "$(json_value "$tmp/labels.json" "['cameras'].__len__()")" = 2 ]
  check "check-labels table" grep -q "cam01" "$tmp/labels.txt"
  # Resuming: a run stopped after one frame, with a torn line appended as a kill would leave it,
  # finishes with the same outputs as an uninterrupted run; another request's progress is refused.
  "$bin" mvbl --dataset="$tmp/seq" --out="$tmp/r1" > /dev/null 2>&1
  "$bin" mvbl --dataset="$tmp/seq" --out="$tmp/r2" --stop_after_frames=1 > /dev/null 2>&1
  check "mvbl progress kept" [ "$(grep -c . "$tmp/r2/mvbl_progress.jsonl")" = 2 ]
  printf '{"frame": 1, "dofs": [0.1' >> "$tmp/r2/mvbl_progress.jsonl"
  "$bin" mvbl --dataset="$tmp/seq" --out="$tmp/r2" > /dev/null 2>&1
  check "mvbl resume" cmp -s "$tmp/r1/meshes.meshes" "$tmp/r2/meshes.meshes"
  check "mvbl resume motion" cmp -s "$tmp/r1/motion.motion" "$tmp/r2/motion.motion"
  check "mvbl progress removed" [ ! -e "$tmp/r2/mvbl_progress.jsonl" ]
  "$bin" mvbl --dataset="$tmp/seq" --out="$tmp/r3" --stop_after_frames=1 > /dev/null 2>&1
  check "mvbl other progress" fails_with "progress of this request" \
    "$bin" mvbl --dataset="$tmp/seq" --stages=pose --out="$tmp/r3"
  check "mvbl bad shard" fails_with "--shard" "$bin" mvbl --dataset="$tmp/seq" --shard=2/2 --out="$tmp/m2"
  check "mvbl negative hand limit weight" fails_with "--hand_limit_weight" "$bin" mvbl \
    --dataset="$tmp/seq" --hand_limit_weight=-1 --out="$tmp/m4"
  check "mvbl unknown camera" fails_with "cam99" "$bin" mvbl --dataset="$tmp/seq" --cameras=cam99 --out="$tmp/m3"
  "$bin" render --dataset="$tmp/seq" --prediction="$tmp/r1" --height=120 --out="$tmp/video.mp4" \
    > "$tmp/render.txt" 2> /dev/null
  check "render writes a video or frames" bash -c "[ -s '$tmp/video.mp4' ] || ls '$tmp'/video/*.png > /dev/null"
  check "render names the side view" grep -q "input view | cam" "$tmp/render.txt"
  check "render unknown camera" fails_with "cam99" "$bin" render --dataset="$tmp/seq" \
    --prediction="$tmp/r1" --camera=cam99 --out="$tmp/x.mp4"
  check "render without meshes" fails_with "meshes.meshes" "$bin" render --dataset="$tmp/seq" \
    --prediction="$tmp/seq" --out="$tmp/x.mp4"
  check "render leaves no video behind on error" [ ! -e "$tmp/x.mp4" ]
  # Import: the sequence written as an EasyMocap folder and imported back fits the same.
  "$bin" to-easymocap --dataset="$tmp/seq" --out="$tmp/em" > /dev/null
  check "to-easymocap writes yml" [ -s "$tmp/em/intri.yml" ] && [ -s "$tmp/em/extri.yml" ]
  character=$(json_value "$tmp/seq/sequence.json" "['character']")
  case "$character" in /*) ;; *) character="$tmp/seq/$character" ;; esac
  "$bin" import --images="$tmp/em/images" --keypoints="$tmp/em/openpose" \
    --masks="$tmp/seq/masks" --calibration="$tmp/em/intri.yml,$tmp/em/extri.yml" \
    --character="$character" --out="$tmp/imported" > "$tmp/import.txt" 2> /dev/null
  check "import summary" grep -q "^import: 2 cameras, 3 frames" "$tmp/import.txt"
  "$bin" mvbl --dataset="$tmp/imported" --stages=pose --out="$tmp/ri" > /dev/null 2>&1
  "$bin" mvbl --dataset="$tmp/seq" --stages=pose --out="$tmp/rs" > /dev/null 2>&1
  check "imported sequence fits the same" python3 -c "import json,sys
a,b=(json.load(open(f)) for f in sys.argv[1:])
sys.exit(not (a.keys()==b.keys() and max(abs(x-y) for f in a for n in a[f] for x,y in zip(a[f][n],b[f][n]))<0.01))" \
    "$tmp/ri/landmarks3d.json" "$tmp/rs/landmarks3d.json"
  check "import needs footage" fails_with "exactly one of --images" "$bin" import \
    --calibration="$tmp/em/intri.yml,$tmp/em/extri.yml" --character="$character" --out="$tmp/i2"
  check "import bad frames" fails_with "frame numbers are" "$bin" import --images="$tmp/em/images" \
    --calibration="$tmp/em/intri.yml,$tmp/em/extri.yml" --character="$character" \
    --frames=100:200 --out="$tmp/i3"
  check "import leaves no sequence on error" [ ! -e "$tmp/i3/sequence.json" ]
  check "synth needs a recipe" fails_with "--recipe" "$bin" synth --out="$tmp/seq2"
  check "synth unknown split" fails_with "no split 'nope'" "$bin" synth \
    --recipe="$here/datasets/cmu_bcn_studio.json" --split=nope --out="$tmp/seq3"
  check "synth bad pose copies" fails_with "--pose_copies: expected a count >= 0" "$bin" synth \
    --recipe="$here/datasets/cmu_bcn_studio.json" --pose_copies=-2 --out="$tmp/seq3"
  # key: masks from the images, scored against the sequence's exact ones; a second run keeps them.
  iou_above() { python3 -c "import json,sys; sys.exit(not json.load(open(sys.argv[1]))['iou_percent_mean'] > float(sys.argv[2]))" "$@"; }
  "$bin" key --dataset="$tmp/seq" --out="$tmp/keyed" > "$tmp/key.json" 2> /dev/null
  check "key writes masks" [ -f "$tmp/keyed/cam01/000002.png" ]
  check "key chroma iou" iou_above "$tmp/key.json" 90
  "$bin" key --dataset="$tmp/seq" --out="$tmp/keyed" > "$tmp/key2.json" 2> /dev/null
  check "key resumes" [ "$(json_value "$tmp/key2.json" "['kept']")" = 6 ]
  "$bin" key --dataset="$tmp/seq" --method=background --background="$tmp/seq/clean_plates" \
    --out="$tmp/keyed_plates" > "$tmp/key3.json" 2> /dev/null
  check "key background iou" iou_above "$tmp/key3.json" 95
  check "key unknown method" fails_with "--method: expected chroma or background, found 'magic'" \
    "$bin" key --dataset="$tmp/seq" --method=magic --out="$tmp/k4"
  check "key missing dataset" fails_with "none/sequence.json" "$bin" key --dataset="$tmp/none"
  check "key needs a dataset" fails_with "^deepcap key: error: --dataset" "$bin" key
  check "key missing clean plate" fails_with "cam0[01].png or .jpg" "$bin" key --dataset="$tmp/seq" \
    --method=background --background="$tmp" --out="$tmp/k5"
  check "key bad screen" fails_with "--screen: expected green or blue" "$bin" key \
    --dataset="$tmp/seq" --screen=red --out="$tmp/k6"
  # Retargeting picks the map from the BVH's joint names (Boxing_Toes: Vicon/MotionBuilder).
  if [ -f "$models/BVH/Boxing_Toes.bvh" ]; then
    "$bin" synth --recipe="$here/datasets/cmu_bcn_studio.json" --motion="$models/BVH/Boxing_Toes.bvh" \
      --frames=1000:1001 --cameras=1 --out="$tmp/boxing" > "$tmp/boxing.json" 2> /dev/null
    check "synth retargets a Vicon BVH" grep -q "vicon_to_bcn_epileptic.json" "$tmp/boxing.json"
    printf 'HIERARCHY\nROOT pelvis\n{\n OFFSET 0 0 0\n CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n End Site\n {\n  OFFSET 0 10 0\n }\n}\nMOTION\nFrames: 1\nFrame Time: 0.04\n0 90 0 0 0 0\n' > "$tmp/unknown.bvh"
    check "synth unknown BVH convention" fails_with "unknown joint naming convention.*pelvis.*maps tried" \
      "$bin" synth --recipe="$here/datasets/cmu_bcn_studio.json" --motion="$tmp/unknown.bvh" \
      --out="$tmp/unknown"
  fi
  # Export: the ground truth and an mvbl prediction, in world coordinates, in each format.
  "$bin" export --prediction="$tmp/seq/gt" --character="$bcn" --format=bvh \
    --out="$tmp/exp/gt.bvh" > "$tmp/export.txt"
  check "export bvh" [ "$(grep -c -e '^Frames: 3$' -e '^ROOT ' "$tmp/exp/gt.bvh")" = 2 ]
  check "export bvh frame rate" grep -q "^Frame Time: 0.00833330$" "$tmp/exp/gt.bvh"  # 120 fps
  check "export places the skeleton on the surface" grep -q "centroids at most [0-9]\{1,2\}\.[0-9]* mm" \
    "$tmp/export.txt"
  "$bin" export --prediction="$tmp/r1" --character="$bcn" --format=gltf --out="$tmp/exp/r1.glb" \
    > /dev/null
  check "export glb" [ "$(head -c 4 "$tmp/exp/r1.glb")" = glTF ]
  "$bin" export --prediction="$tmp/r1" --character="$bcn" --format=obj --frames=1:3 \
    --out="$tmp/exp/obj" > /dev/null
  check "export obj per frame" [ -f "$tmp/exp/obj/000001.obj" ] && [ -f "$tmp/exp/obj/000002.obj" ] \
    && [ ! -e "$tmp/exp/obj/000000.obj" ]
  "$bin" export --prediction="$tmp/r1" --character="$bcn" --format=ply --out="$tmp/exp/ply" > /dev/null
  check "export ply per frame" [ "$(ls "$tmp/exp/ply" | grep -c '\.ply$')" = 3 ]
  check "export missing folder" fails_with "nope: expected a prediction folder" "$bin" export \
    --prediction="$tmp/nope" --character="$bcn" --format=bvh --out="$tmp/exp/x.bvh"
  mkdir -p "$tmp/no_report" "$tmp/shifted"
  cp "$tmp/r1/motion.motion" "$tmp/r1/meshes.meshes" "$tmp/no_report/"
  check "export needs the translations" fails_with "report.json: not found" "$bin" export \
    --prediction="$tmp/no_report" --character="$bcn" --format=bvh --out="$tmp/exp/x.bvh"
  cp "$tmp/r1/motion.motion" "$tmp/r1/meshes.meshes" "$tmp/shifted/"
  python3 -c "import json,sys; r=json.load(open(sys.argv[1]))
for f in r['frames'].values(): f['translation_mm'][0]+=1000
json.dump(r,open(sys.argv[2],'w'))" "$tmp/r1/report.json" "$tmp/shifted/report.json"
  check "export checks the placement" fails_with "centroid is 1[0-9]{3} mm from that of meshes.meshes" \
    "$bin" export --prediction="$tmp/shifted" --character="$bcn" --format=gltf --out="$tmp/exp/x.glb"
  check "export leaves nothing behind on error" [ ! -e "$tmp/exp/x.bvh" ] && [ ! -e "$tmp/exp/x.glb" ]
  # infer's DOFs are camera-relative: the export must turn them into the world of its meshes.
  "$bin" train --net=posenet --dataset="$tmp/seq" --out="$tmp/run" --iterations=2 --batch=2 \
    --checkpoint_every=2 > /dev/null 2>&1
  "$bin" infer --run="$tmp/run" --dataset="$tmp/seq" --out="$tmp/inf" > /dev/null 2>&1
  "$bin" infer --run="$tmp/run" --dataset="$tmp/seq" --batch=2 --out="$tmp/inf_batch" > /dev/null 2>&1
  check "infer --batch predicts as one frame at a time" python3 -c "import json,sys
a, b = (json.load(open(d + '/landmarks3d.json')) for d in sys.argv[1:])
sys.exit(not (a.keys() == b.keys() and len(a) == 3 and all(abs(p - q) < 1e-3 for f in a
    for k in a[f] for p, q in zip(a[f][k], b[f][k]))))" "$tmp/inf" "$tmp/inf_batch"
  "$bin" export --prediction="$tmp/inf" --character="$bcn" --format=bvh --out="$tmp/exp/inf.bvh" \
    > "$tmp/export_infer.txt"
  check "export places infer's skeleton in the world" grep -q "centroids at most 0.0[0-9] mm" \
    "$tmp/export_infer.txt"
  # mvbl --init: each frame from a prediction (infer's camera-relative DOFs folded into the world).
  "$bin" mvbl --dataset="$tmp/seq" --init="$tmp/inf" --out="$tmp/init_inf" > "$tmp/init_inf.txt" 2>&1
  check "mvbl --init from infer" grep -q "starts from the infer prediction" "$tmp/init_inf.txt"
  check "mvbl --init fits every frame" python3 -c "import json,sys; f=json.load(open(sys.argv[1]))['frames']
sys.exit(not (len(f) == 3 and all(v['status'] == 'fitted' for v in f.values())))" "$tmp/init_inf/report.json"
  check "mvbl --init needs every frame" fails_with "expected every frame to fit; 2 missing \(1, 2\)" \
    "$bin" mvbl --dataset="$tmp/seq" --init="$tmp/m0" --stages=pose --out="$tmp/init_m0"
  check "mvbl --init names a missing folder" fails_with "$tmp/none: expected a prediction folder" \
    "$bin" mvbl --dataset="$tmp/seq" --init="$tmp/none" --out="$tmp/init_none"
  # The ground truth scored as a prediction is perfect (AUC 100 x 30/31: nothing is below 0 mm).
  mkdir -p "$tmp/pred" "$tmp/empty"
  cp "$tmp/seq/gt/landmarks3d.json" "$tmp/seq/gt/meshes.meshes" "$tmp/pred/"
  "$bin" eval --dataset="$tmp/seq" --prediction="$tmp/pred" --pose_every=1 --surface_every=1 \
    --joints=17 --out="$tmp/eval.json" --csv="$tmp/eval.csv" --plot="$tmp/eval.png" > /dev/null
  check "eval pck" [ "$(json_value "$tmp/eval.json" "['PCK3D']")" = 100.0 ]
  check "eval auc" [ "$(json_value "$tmp/eval.json" "['AUC'].__round__(6)")" = 96.774194 ]
  check "eval amviou" [ "$(json_value "$tmp/eval.json" "['AMVIoU']")" = 100.0 ]
  check "eval frames" [ "$(json_value "$tmp/eval.json" "['frames_pose']")" = 3 ]
  check "eval csv and plot" [ "$(wc -l < "$tmp/eval.csv")" -eq 4 ] && [ -s "$tmp/eval.png" ]
  "$bin" eval --dataset="$tmp/seq" --compare="$tmp/pred,$tmp/pred" --labels=A,B \
    --pose_every=1 --surface_every=1 > "$tmp/compare.txt"
  check "eval compare" grep -q "^B .* 100.00 " "$tmp/compare.txt"
  check "eval needs landmarks" fails_with "landmarks3d.json" "$bin" eval --dataset="$tmp/seq" \
    --prediction="$tmp/empty" --out="$tmp/eval2.json"
  # Degenerate footage (issue 15): frame 0 without any detection, frame 1 with NaN, Infinity and
  # a negative confidence in cam00's OpenPose file (as Python's json writes them), frame 2 with
  # the person gone from cam01 (no detection, an empty mask). mvbl and infer go on, name what was
  # degenerate per frame in report.json and write no NaN.
  cp -r "$tmp/seq" "$tmp/dg"
  python3 - "$tmp/dg" <<'PY'
import json, struct, sys, zlib
seq = sys.argv[1]
def keypoints(cam, frame): return f"{seq}/keypoints/{cam}/{frame:06d}_keypoints.json"
def nobody(cam, frame): json.dump({"version": 1.3, "people": []}, open(keypoints(cam, frame), "w"))
nobody("cam00", 0)
nobody("cam01", 0)
j = json.load(open(keypoints("cam00", 1)))
k = j["people"][0]["pose_keypoints_2d"]
k[15], k[19], k[23] = float("nan"), float("inf"), -0.5  # x of 5, y of 6, confidence of 7
json.dump(j, open(keypoints("cam00", 1), "w"))
nobody("cam01", 2)
mask = f"{seq}/masks/cam01/000002.png"
w, h = struct.unpack(">II", open(mask, "rb").read()[16:24])
chunk = lambda t, d: struct.pack(">I", len(d)) + t + d + struct.pack(">I", zlib.crc32(t + d))
open(mask, "wb").write(b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, 0, 0, 0, 0))
                       + chunk(b"IDAT", zlib.compress(b"\0" * (w + 1) * h)) + chunk(b"IEND", b""))
PY
  all_finite() {  # all_finite DIR: landmarks3d.json and meshes.meshes hold finite numbers only
    python3 -c "import json,math,sys
l=json.load(open(sys.argv[1]+'/landmarks3d.json'))
ok=all(math.isfinite(x) for f in l.values() for p in f.values() for x in p)
ok&=all(math.isfinite(float(x)) for line in open(sys.argv[1]+'/meshes.meshes').readlines()[1:] for x in line.split())
sys.exit(not ok)" "$1"
  }
  report_check() {  # report_check REPORT CONDITION: a Python condition on f, the report's frames
    python3 -c "import json,sys; f=json.load(open(sys.argv[1]))['frames']; sys.exit(not ($2))" "$1"
  }
  "$bin" mvbl --dataset="$tmp/dg" --out="$tmp/dg_mvbl" > /dev/null 2>&1
  check "mvbl degenerate: no detections at the first frame" report_check "$tmp/dg_mvbl/report.json" \
    "f['0']['status'] == 'initial' and f['0']['warnings'] == ['no_detections']"
  check "mvbl degenerate: NaN, Infinity, negative confidence" report_check "$tmp/dg_mvbl/report.json" \
    "f['1']['status'] == 'fitted' and f['1']['warnings'] == ['invalid_keypoint:cam00/landmark %d' % m for m in (5, 6, 7)]"
  check "mvbl degenerate: the person left a camera" report_check "$tmp/dg_mvbl/report.json" \
    "f['2']['status'] == 'fitted' and f['2']['warnings'] == ['empty_mask:cam01', 'detections_in_one_camera:cam00']"
  check "mvbl degenerate: no NaN" all_finite "$tmp/dg_mvbl"
  "$bin" mvbl --dataset="$tmp/seq" --cameras=cam00 --stages=pose --out="$tmp/dg_one" > /dev/null 2>&1
  check "mvbl one camera" report_check "$tmp/dg_one/report.json" \
    "all(e['status'] == 'fitted' and e['warnings'] == ['one_camera'] for e in f.values())"
  # Frames 100 and 101 (numbers that are not positions), 3 cameras.
  "$bin" synth --recipe="$here/datasets/cmu_bcn_studio.json" --frames=100:102 --cameras=3 \
    --out="$tmp/num" > /dev/null 2>&1
  # cam01 turned about its vertical axis to look away from the person, its detections kept: every
  # landmark lies behind it (this once ended the fit: "frame 100: the keypoint term cannot be
  # evaluated: a landmark is behind a camera"); they are left out and named.
  cp -r "$tmp/num" "$tmp/behind"
  python3 - "$tmp/behind" <<'PY'
import json, sys
seq = sys.argv[1]
lines = open(seq + "/calibration.calibration").read().split("\n")
camera = None
for i, line in enumerate(lines):
    if line.startswith("name"): camera = line.split()[1]
    if camera == "cam01" and line.strip().startswith("extrinsic"):
        v = [float(x) for x in line.split()[1:]]
        for q in range(4): v[q], v[8 + q] = -v[q], -v[8 + q]  # rows x and z of [R|t]: Ry(pi)
        lines[i] = "  extrinsic   " + " ".join(repr(x) for x in v)
open(seq + "/calibration.calibration", "w").write("\n".join(lines))
PY
  check "mvbl landmark behind a camera goes on" "$bin" mvbl --dataset="$tmp/behind" --stages=pose \
    --out="$tmp/behind_mvbl" > /dev/null 2>&1
  check "mvbl names landmarks behind a camera" report_check "$tmp/behind_mvbl/report.json" \
    "any(w.startswith('behind_camera:cam01/landmark ') for e in f.values() for w in e['warnings'])"
  check "mvbl behind a camera: no NaN" all_finite "$tmp/behind_mvbl"
  "$bin" infer --run="$tmp/run" --dataset="$tmp/dg" --out="$tmp/dg_inf" > /dev/null 2>&1
  check "infer holds a frame without detections" report_check "$tmp/dg_inf/report.json" \
    "f['0']['status'] == 'held' and f['0']['held_from'] == 1 and f['0']['warnings'] == ['no_detections']"
  check "infer names NaN, Infinity, negative confidence" report_check "$tmp/dg_inf/report.json" \
    "f['1']['status'] == 'predicted' and f['1']['warnings'] == ['invalid_keypoint:cam00/landmark %d' % m for m in (5, 6, 7)]"
  check "infer degenerate: every frame, no NaN" all_finite "$tmp/dg_inf"
  check "eval scores the held frames" "$bin" eval --dataset="$tmp/seq" --prediction="$tmp/dg_inf" \
    --pose_every=1 --surface_every=1 --out="$tmp/dg_eval.json"
  # eval still refuses a NaN prediction (null in JSON), naming the frame and the landmark.
  mkdir -p "$tmp/nan_pred"
  cp "$tmp/dg_inf/meshes.meshes" "$tmp/nan_pred/"
  name=$(python3 -c "import json,sys; l=json.load(open(sys.argv[1])); n=sorted(l['1'])[0]; l['1'][n][1]=None
json.dump(l,open(sys.argv[2],'w')); print(n)" "$tmp/dg_inf/landmarks3d.json" "$tmp/nan_pred/landmarks3d.json")
  check "eval refuses NaN by frame and landmark" fails_with "frame 1, '$name'" "$bin" eval \
    --dataset="$tmp/seq" --prediction="$tmp/nan_pred" --pose_every=1 --out="$tmp/nan_eval.json"
  # --frames selects by frame number on every command that reads a sequence or a prediction.
  keys_are() { [ "$(json_value "$1" ".keys().__str__()")" = "dict_keys($2)" ]; }
  "$bin" mvbl --dataset="$tmp/num" --frames=101:102 --stages=pose --out="$tmp/num_mvbl" > /dev/null 2>&1
  check "mvbl frames by number" keys_are "$tmp/num_mvbl/landmarks3d.json" "['101']"
  check "mvbl unknown frame number" fails_with "^deepcap mvbl: error: --frames '0:2': selects no frame \(the frame numbers are 100\.\.101, 2 frames\)$" \
    "$bin" mvbl --dataset="$tmp/num" --frames=0:2 --out="$tmp/num_x"
  "$bin" infer --run="$tmp/run" --dataset="$tmp/num" --frames=100 --out="$tmp/num_inf" > /dev/null 2>&1
  check "infer frames by number" keys_are "$tmp/num_inf/landmarks3d.json" "['100']"
  check "infer unknown frame number" fails_with "frame 1 is not in the sequence \(the frame numbers are 100\.\.101" \
    "$bin" infer --run="$tmp/run" --dataset="$tmp/num" --frames=1 --out="$tmp/num_x"
  check "train frames by number" "$bin" train --net=posenet --dataset="$tmp/num" --frames=101 \
    --iterations=1 --batch=1 --mean_pose_frames=0 --out="$tmp/num_run" > /dev/null 2>&1
  check "train unknown frame number" fails_with "frames '0:1'.*frame numbers are 100\.\.101" "$bin" train \
    --net=posenet --dataset="$tmp/num" --frames=0:1 --out="$tmp/num_run2"
  check "adapt unknown frame number" fails_with "frames '0:1'.*frame numbers are 100\.\.101" "$bin" adapt \
    --run="$tmp/run" --dataset="$tmp/num" --input_camera=cam00 --frames=0:1 --out="$tmp/num_adapt"
  "$bin" check-labels --dataset="$tmp/num" --frames=100 --out="$tmp/num_labels.json" > /dev/null 2>&1
  check "check-labels frames by number" [ -s "$tmp/num_labels.json" ]
  check "check-labels unknown frame number" fails_with "frame numbers are 100\.\.101" "$bin" check-labels \
    --dataset="$tmp/num" --frames=0 --out="$tmp/num_labels2.json"
  "$bin" render --dataset="$tmp/num" --prediction="$tmp/num_mvbl" --frames=101 --height=60 \
    --out="$tmp/num_render" > /dev/null 2>&1
  check "render frames by number" bash -c "ls '$tmp'/num_render/*101*.png > /dev/null"
  check "render unknown frame number" fails_with "frame numbers are 101\.\.101, 1 frames" "$bin" render \
    --dataset="$tmp/num" --prediction="$tmp/num_mvbl" --frames=100 --out="$tmp/num_render2"
  "$bin" export --prediction="$tmp/num_mvbl" --character="$bcn" --format=obj --frames=101 \
    --out="$tmp/num_obj" > /dev/null
  check "export frames by number" [ -f "$tmp/num_obj/000101.obj" ]
  check "export unknown frame number" fails_with "frame numbers are 101\.\.101" "$bin" export \
    --prediction="$tmp/num_mvbl" --character="$bcn" --format=obj --frames=0 --out="$tmp/num_obj2"
fi

check "missing character" fails_with "not found" "$bin" info --character="$tmp/none.character"
printf 'skeletool character file v1.0\nbogus\n' > "$tmp/bad.character"
check "bad character names file and line" fails_with "bad.character:2" "$bin" info --character="$tmp/bad.character"
"$bin" train --help > "$tmp/help" 2>&1
check "help exits 0" [ $? -eq 0 ]
check "help lists the command's flags" grep -q -e "-crop_jitter" "$tmp/help"
check "help leaves out torch's flags" bash -c "! grep -q caffe2 '$tmp/help'"
check "defnet needs a posenet run" fails_with "^deepcap train: error: --posenet" "$bin" train \
  --net=defnet --dataset="$tmp" --out="$tmp/d"
check "posenet refuses --posenet" fails_with "only for --net=defnet" "$bin" train --net=posenet \
  --posenet="$tmp" --dataset="$tmp" --out="$tmp/p"
check "posenet refuses --pose_folds" fails_with "^deepcap train: error: --pose_folds: only for --net=defnet$" \
  "$bin" train --net=posenet --pose_folds="$tmp" --dataset="$tmp" --out="$tmp/p"
check "pose folds not with augmented poses" fails_with "^deepcap train: error: --pose_folds: not with" \
  "$bin" train --net=defnet --posenet="$tmp" --pose_folds="$tmp" --posenet_on_augmented_crops \
  --dataset="$tmp" --out="$tmp/d"
check "unknown net" fails_with "expected posenet or defnet" "$bin" train --net=other
check "defnet scale range" fails_with "silhouette_scale" "$bin" train --net=defnet \
  --posenet="$tmp" --dataset="$tmp" --out="$tmp/d" --silhouette_scale=2
check "export abc" fails_with "Alembic is not packaged in Debian 12.*--format=gltf" "$bin" export \
  --prediction="$tmp" --format=abc --out="$tmp/x.abc"
check "export bad format" fails_with "^deepcap export: error: --format: expected bvh, gltf, obj, ply or abc, found 'fbx'$" \
  "$bin" export --prediction="$tmp" --format=fbx --out="$tmp/x.fbx"
check "export bvh needs a .bvh" fails_with "--out: expected a .bvh file" "$bin" export \
  --prediction="$tmp" --format=bvh --out="$tmp/x.txt"
check "export bvh unit" fails_with "--bvh_unit: expected mm, cm or m, found 'inch'" "$bin" export \
  --prediction="$tmp" --format=bvh --bvh_unit=inch --out="$tmp/x.bvh"
"$bin" frobnicate > /dev/null 2>&1 && { echo "FAILED: unknown command exits 0"; failures=$((failures + 1)); }

echo "cli: $passed passed, $failures failed, $skipped skipped"
[ "$failures" -eq 0 ]
