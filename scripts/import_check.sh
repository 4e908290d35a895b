#!/usr/bin/env bash
# The real-footage path end to end on a synthetic green-screen sequence: the sequence is written as
# an EasyMocap folder (JPEG images, OpenPose JSON, intri.yml/extri.yml in metres; no masks),
# imported with `deepcap import`, keyed with `deepcap key`, and fitted with `mvbl`; the fit is
# scored against the original's ground truth beside mvbl on the original (exact masks, its own
# Skeletool calibration). Fails unless 3DPCK and MPJPE-PA agree within 1 (point, mm) and AMVIoU
# within 1 point.
# Usage: scripts/import_check.sh [bcn|ddc]   (bcn: Debian's assimp-testmodels; ddc: ../shared)
set -euo pipefail
cd "$(dirname "$0")/.."
which=${1:-bcn}
bin=build/bin/deepcap
out=out/import_check/$which
graph=()
case "$which" in
  bcn)
    recipe=datasets/cmu_bcn_greenscreen.json frames=0:600:30
    character=/usr/share/assimp/models/X/BCN_Epileptic.X ;;
  ddc)
    recipe=datasets/ddc_greenscreen.json frames=800:1000:10
    character=../shared/data/ddc/ddc.character ;;
  *) echo "usage: $0 [bcn|ddc]" >&2; exit 2 ;;
esac
start=$(date +%s)
rm -rf "$out"
mkdir -p "$out"
echo "== synth $recipe --frames=$frames =="
"$bin" synth --recipe="$recipe" --split=test --frames="$frames" --out="$out/original" > /dev/null
# The original's graph (DDC: the recipe's graph mesh), given to import as a user would.
[ -f "$out/original/graph.json" ] && graph=(--graph="$out/original/graph.json")
echo "== to-easymocap, import, key =="
"$bin" to-easymocap --dataset="$out/original" --out="$out/easymocap"
"$bin" import --images="$out/easymocap/images" --keypoints="$out/easymocap/openpose" \
  --calibration="$out/easymocap/intri.yml,$out/easymocap/extri.yml" --character="$character" \
  "${graph[@]}" --out="$out/imported"
"$bin" key --dataset="$out/imported"
# The keyed masks against the exact ones.
"$bin" key --dataset="$out/original" --out="$out/keyed_scored" 2> /dev/null |
  grep -E '"iou_percent_(mean|min)"' 
echo "== mvbl on both =="
OMP_NUM_THREADS=1 "$bin" mvbl --dataset="$out/original" --out="$out/mvbl_original" 2> /dev/null
OMP_NUM_THREADS=1 "$bin" mvbl --dataset="$out/imported" --out="$out/mvbl_imported" 2> /dev/null
echo "== eval against the original's ground truth =="
"$bin" eval --dataset="$out/original" --compare="$out/mvbl_original,$out/mvbl_imported" \
  --labels=original,imported+keyed --pose_every=1 --surface_every=1 --out="$out/eval.json"
python3 - "$out/eval.json" << 'EOF'
import json, sys
r = json.load(open(sys.argv[1]))
a, b = r["original"], r["imported+keyed"]
checks = [("PCK3D", 1.0), ("MPJPE_PA_mm", 1.0), ("AMVIoU", 1.0)]
ok = True
for key, tolerance in checks:
    d = b[key] - a[key]
    good = abs(d) <= tolerance
    ok &= good
    print(f"{key:12s} original {a[key]:7.2f}  imported {b[key]:7.2f}  difference {d:+.2f} "
          f"(bar {tolerance}) {'ok' if good else 'FAILED'}")
sys.exit(0 if ok else 1)
EOF
echo "import_check: $which done in $(( $(date +%s) - start )) s"
