#!/usr/bin/env bash
# Output folders that cannot be written, and full disks (issue 15):
# - every long command (synth, mvbl, train, infer, import, key, export) refuses, before any work,
#   an output folder it cannot create files in: one stderr line naming the folder, non-zero exit;
# - a write that fails mid-way is a one-line error naming the file, that leaves no temporary and
#   no corrupt output: started again with room, the command ends with the bytes of a run that
#   never failed. A full disk is simulated without root by RLIMIT_FSIZE: in
#   `(trap '' XFSZ; ulimit -f N; deepcap ...)` a write beyond N KiB fails with EFBIG;
# - a torn last line of mvbl's progress file is dropped on resume.
# Usage: write_errors_test.sh BIN SHARED_DIR ASSIMP_MODELS
set -u
# shellcheck disable=SC2034  # SHARED_DIR: the arguments are those of cli_test.sh
bin=$1 shared=$2 models=$3
here=$(cd "$(dirname "$0")/../.." && pwd)
tmp=$(mktemp -d)
trap 'chmod -R u+w "$tmp" 2> /dev/null; rm -rf "$tmp"' EXIT
. "$(dirname "$0")/check_lib.sh"
# one_line_error PATTERN CMD...: non-zero exit, one stderr line, matching PATTERN.
one_line_error() {
  local pattern=$1
  shift
  "$@" > /dev/null 2> "$tmp/err" && { echo "  exit 0"; return 1; }
  if [ "$(wc -l < "$tmp/err")" -ne 1 ] || ! grep -q -E -e "$pattern" "$tmp/err"; then
    sed 's/^/  stderr: /' "$tmp/err" | tail -3
    return 1
  fi
}
# fails_full KIB PATTERN CMD...: with files limited to KIB KiB, non-zero exit and the last stderr
# line (progress lines come before it) matching PATTERN.
fails_full() {
  local kib=$1 pattern=$2
  shift 2
  (trap '' XFSZ; ulimit -f "$kib"; "$@") > /dev/null 2> "$tmp/err" && { echo "  exit 0"; return 1; }
  tail -1 "$tmp/err" | grep -q -E -e "$pattern" || { tail -2 "$tmp/err" | sed 's/^/  stderr: /'; return 1; }
}
no_temporaries() { [ -z "$(find "$1" -name '.*.tmp[0-9]*' 2> /dev/null)" ]; }
same_tree() {  # same_tree REF DIR [NAME...]: same files, same bytes (NAMEs left out)
  local skip=(-false) name
  for name in "${@:3}"; do skip+=(-o -name "$name"); done
  diff <(cd "$1" && find . \( -type f -o -type l \) ! \( "${skip[@]}" \) | LC_ALL=C sort | xargs -d '\n' md5sum) \
    <(cd "$2" && find . \( -type f -o -type l \) ! \( "${skip[@]}" \) | LC_ALL=C sort | xargs -d '\n' md5sum) |
    head -10
  [ "${PIPESTATUS[0]}" -eq 0 ]
}

bcn=$models/X/BCN_Epileptic.X
if [ ! -f "$bcn" ]; then
  echo "skipping: $bcn not found (assimp-testmodels)"
  exit 0
fi
recipe=$here/datasets/cmu_bcn_studio.json
seq=$tmp/seq
synth() { "$bin" synth --recipe="$recipe" --frames=0:3 --cameras=2 --threads=2 --out="$1"; }
mvbl() { "$bin" mvbl --dataset="$seq" --pose_iterations=10 --deformation_iterations=2 --out="$1"; }
train() { "$bin" train --net=posenet --dataset="$seq" --width=4 --input=32 --mean_pose_frames=2 \
  --iterations=4 --batch=2 --checkpoint_every=2 --threads=2 --out="$1"; }
synth "$seq" > /dev/null 2>&1 || { echo "FAILED: synth"; exit 1; }
mvbl "$tmp/mvbl" > /dev/null 2>&1 || { echo "FAILED: mvbl"; exit 1; }
train "$tmp/run" > /dev/null 2>&1 || { echo "FAILED: train"; exit 1; }
"$bin" to-easymocap --dataset="$seq" --out="$tmp/em" > /dev/null || { echo "FAILED: to-easymocap"; exit 1; }
character=$(python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['character'])" "$seq/sequence.json")
case "$character" in /*) ;; *) character="$seq/$character" ;; esac

# 1. Output folders that cannot be written: below a regular file (an error for root too), and,
#    when not root, a read-only folder.
touch "$tmp/file"
bad=$tmp/file/out
unwritable() {  # unwritable COMMAND FOLDER CMD...
  local command=$1 folder=$2
  shift 2
  check "$command refuses $folder" one_line_error \
    "^deepcap $command: error: $folder: cannot create files in the output folder \(.+\)$" "$@"
}
unwritable synth "$bad" synth "$bad"
unwritable mvbl "$bad" mvbl "$bad"
unwritable train "$bad" train "$bad"
unwritable infer "$bad" "$bin" infer --run="$tmp/run" --dataset="$seq" --out="$bad"
unwritable import "$bad" "$bin" import --images="$tmp/em/images" --keypoints="$tmp/em/openpose" \
  --calibration="$tmp/em/intri.yml,$tmp/em/extri.yml" --character="$character" --out="$bad"
unwritable key "$bad" "$bin" key --dataset="$seq" --out="$bad"
unwritable export "$bad" "$bin" export --prediction="$tmp/mvbl" --character="$character" \
  --format=bvh --out="$bad/x.bvh"
unwritable export "$bad" "$bin" export --prediction="$tmp/mvbl" --character="$character" \
  --format=obj --out="$bad"
check "nothing made below the file" [ -f "$tmp/file" ]
if [ "$(id -u)" != 0 ]; then
  mkdir "$tmp/read_only" && chmod 555 "$tmp/read_only"
  unwritable synth "$tmp/read_only/seq" synth "$tmp/read_only/seq"
  unwritable mvbl "$tmp/read_only" mvbl "$tmp/read_only"
  unwritable train "$tmp/read_only/run" train "$tmp/read_only/run"
  chmod 755 "$tmp/read_only"
else
  echo "as root: the read-only folder checks are skipped (root writes anywhere)"
fi

# 2. Full disk mid-way: an error naming the file, no temporary, no cut file under a final name
#    (every file that the uninterrupted run also writes is its bytes), and a rerun with room ends
#    where the uninterrupted run does. The limits are set between the sizes of the files written
#    first and of a later, bigger one.
no_corrupt() {  # no_corrupt REF DIR: DIR's files that REF has too are the same bytes
  local file bad=0
  while read -r file; do
    [ -e "$1/$file" ] && ! cmp -s "$1/$file" "$2/$file" && { echo "  cut: $file"; bad=1; }
  done < <(cd "$2" && find . -type f)
  [ $bad -eq 0 ]
}
full_disk() {  # full_disk NAME KIB REF DIR CMD...: fails, leaves nothing corrupt
  local name=$1 kib=$2 ref=$3 dir=$4
  shift 4
  check "$name on a full disk" fails_full "$kib" \
    "^deepcap $name: error: $dir/.+: (cannot write the (file|progress file)|cannot place .+) \(File too large\)$" \
    "$@"
  check "$name leaves no temporary" no_temporaries "$dir"
  [ -n "$ref" ] && check "$name leaves no cut file" no_corrupt "$ref" "$dir"
}
full_disk synth 64 "$seq" "$tmp/seq_full" synth "$tmp/seq_full"
synth "$tmp/seq_full" > /dev/null 2>&1
check "synth resumed after a full disk" same_tree "$seq" "$tmp/seq_full"

# mvbl's progress (~62 KB a frame here) fits, meshes.meshes (~440 KB) does not.
full_disk mvbl 190 "$tmp/mvbl" "$tmp/mvbl_full" mvbl "$tmp/mvbl_full"
check "mvbl writes no meshes" [ ! -e "$tmp/mvbl_full/meshes.meshes" ]
fitted=$(($(grep -c . "$tmp/mvbl_full/mvbl_progress.jsonl") - 1))
check "mvbl keeps its progress" [ "$fitted" -ge 1 ]
# 3. A torn last progress line (a disk that filled mid-line) is dropped on resume.
tail -n 1 "$tmp/mvbl_full/mvbl_progress.jsonl" | head -c 100 > "$tmp/torn"  # a line's start
cat "$tmp/torn" >> "$tmp/mvbl_full/mvbl_progress.jsonl"
mvbl "$tmp/mvbl_full" > /dev/null 2> "$tmp/mvbl_full.err"
check "mvbl resumes after a torn line" grep -q "resuming after $fitted fitted frames" "$tmp/mvbl_full.err"
check "mvbl resumed after a full disk" same_tree "$tmp/mvbl" "$tmp/mvbl_full" timings.json

# The checkpoint (~150 KB) does not fit. (No reference for the files: log.csv and loss.png are
# rewritten at each checkpoint, so the first ones differ from the last; the resume checks them.)
full_disk train 64 "" "$tmp/run_full" train "$tmp/run_full"
check "train writes no model" [ ! -e "$tmp/run_full/posenet.pt" ]
train "$tmp/run_full" > /dev/null 2>&1
check "train resumed after a full disk" same_tree "$tmp/run" "$tmp/run_full" timing.csv

"$bin" infer --run="$tmp/run" --dataset="$seq" --out="$tmp/pred" > /dev/null 2>&1
full_disk infer 64 "$tmp/pred" "$tmp/pred_full" \
  "$bin" infer --run="$tmp/run" --dataset="$seq" --out="$tmp/pred_full"
check "infer writes no meshes" [ ! -e "$tmp/pred_full/meshes.meshes" ]

"$bin" key --dataset="$seq" --threads=1 --out="$tmp/masks" > /dev/null 2>&1
full_disk key 1 "$tmp/masks" "$tmp/masks_full" \
  "$bin" key --dataset="$seq" --threads=1 --out="$tmp/masks_full"

# A copied JPEG (~48 KB) does not fit.
full_disk import 32 "" "$tmp/imported_full" "$bin" import --images="$tmp/em/images" \
  --keypoints="$tmp/em/openpose" --copy_images --calibration="$tmp/em/intri.yml,$tmp/em/extri.yml" \
  --character="$character" --out="$tmp/imported_full"
check "import leaves no sequence" [ ! -e "$tmp/imported_full/sequence.json" ]

"$bin" export --prediction="$tmp/mvbl" --character="$character" --format=obj \
  --out="$tmp/export" > /dev/null
full_disk export 64 "$tmp/export" "$tmp/export_full" "$bin" export --prediction="$tmp/mvbl" \
  --character="$character" --format=obj --out="$tmp/export_full"

echo "write_errors_test: $passed passed, $failures failed"
[ $failures -eq 0 ]
