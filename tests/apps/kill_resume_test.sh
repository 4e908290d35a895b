#!/usr/bin/env bash
# Kill and resume (issue 15): `deepcap synth`, `mvbl` and `train` (PoseNet, then DefNet) killed
# with SIGKILL at seeded random points, each started again with the same command, end with outputs
# byte for byte those of an uninterrupted run: the same file names (no temporaries left behind),
# each file the same bytes (cmp).
#
# Each command runs once uninterrupted (the reference, timed), then in a fresh folder it is
# started and killed until KILLS starts were killed, each after a delay drawn from a seeded RNG
# over the reference's duration (each start resumes what the killed ones left; one that finishes
# first is compared and the folder started afresh), then run to completion and compared.
# Files that legitimately differ, because they hold wall-clock times and nothing else:
#   mvbl:  timings.json (each frame's pose/deformation/refinement seconds; report.json has none)
#   train: timing.csv   (each iteration's seconds; log.csv holds the losses and learning rate)
# synth writes no times (its stdout report does). Nothing else is left out.
# Usage: kill_resume_test.sh BIN SHARED_DIR ASSIMP_MODELS [SEED [KILLS]]
#   KILL_RESUME_COMMANDS="synth mvbl posenet defnet" (the default) picks the commands killed.
set -u
# shellcheck disable=SC2034  # SHARED_DIR: the arguments are those of cli_test.sh
bin=$1 shared=$2 models=$3 seed=${4:-15} kills=${5:-3}
commands=" ${KILL_RESUME_COMMANDS:-synth mvbl posenet defnet} "
selected() { [[ $commands == *" $1 "* ]]; }
here=$(cd "$(dirname "$0")/../.." && pwd)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
. "$(dirname "$0")/check_lib.sh"
now_ms() { echo $(($(date +%s%N) / 1000000)); }
RANDOM=$seed  # bash's generator, seeded: the same kill points every run

# same_tree REF DIR [NAME...]: the same files (regular files and links, by relative path; the
# NAMEs left out) with the same bytes; the differences are printed.
same_tree() {
  local ref=$1 dir=$2 name
  shift 2
  local skip=(-false)
  for name in "$@"; do skip+=(-o -name "$name"); done
  (cd "$ref" && find . \( -type f -o -type l \) ! \( "${skip[@]}" \) | LC_ALL=C sort) > "$tmp/ref.list"
  (cd "$dir" && find . \( -type f -o -type l \) ! \( "${skip[@]}" \) | LC_ALL=C sort) > "$tmp/dir.list"
  if ! diff "$tmp/ref.list" "$tmp/dir.list" > "$tmp/list.diff"; then
    echo "  file lists differ (< reference, > resumed):"
    head -20 "$tmp/list.diff" | sed 's/^/    /'
    return 1
  fi
  local differ=0 file
  while read -r file; do
    if ! cmp -s "$ref/$file" "$dir/$file"; then
      [ $differ -lt 10 ] && echo "  differs: $file ($(cmp "$ref/$file" "$dir/$file" 2>&1 | head -1))"
      differ=$((differ + 1))
    fi
  done < "$tmp/ref.list"
  [ $differ -eq 0 ] || { echo "  $differ of $(wc -l < "$tmp/ref.list") files differ"; return 1; }
}

# reference NAME CMD...: runs CMD uninterrupted, sets ref_ms to its duration.
reference() {
  local name=$1 start
  shift
  start=$(now_ms)
  "$@" > "$tmp/$name.ref.out" 2> "$tmp/$name.ref.err" ||
    { echo "FAILED: $name reference run: $(tail -1 "$tmp/$name.ref.err")"; failures=$((failures + 1)); }
  ref_ms=$(($(now_ms) - start))
}

# kill_and_resume NAME REF DIR SKIP CMD...: starts CMD (which writes DIR) and kills it with -9
# after a delay drawn in [0, ref_ms), again and again, each start resuming what the killed ones
# left, until KILLS starts were killed; a start that finishes before its kill (little was left)
# is compared with REF (a resume too) and DIR is started afresh. Then CMD runs to completion and
# DIR is compared with REF, the files named SKIP (space-separated) left out.
kill_and_resume() {
  local name=$1 ref=$2 dir=$3 left_out=$4 k=0 starts=0 delay pid status outcomes=""
  shift 4
  # shellcheck disable=SC2086
  while [ $k -lt "$kills" ] && [ $starts -lt $((3 * kills)) ]; do
    starts=$((starts + 1))
    delay=$(((RANDOM * 32768 + RANDOM) % ref_ms))
    "$@" > /dev/null 2> "$tmp/$name.start$starts.err" &
    pid=$!  # deepcap itself ("$1" is the program, not a shell function)
    sleep "$(printf '%d.%03d' $((delay / 1000)) $((delay % 1000)))"
    kill -9 "$pid" 2> /dev/null
    { wait "$pid"; } 2> /dev/null  # without bash's "Killed" notice
    status=$?
    if [ $status -eq 137 ]; then  # killed
      k=$((k + 1))
      outcomes+=" ${delay}ms:killed"
    elif [ $status -eq 0 ]; then  # finished: a resumed run's outputs, then afresh
      outcomes+=" ${delay}ms:finished"
      check "$name: a resumed run that finished before its kill has the same bytes" \
        same_tree "$ref" "$dir" $left_out
      rm -rf "$dir"
    else
      outcomes+=" ${delay}ms:exit$status"
      echo "FAILED: $name start $starts: $(tail -1 "$tmp/$name.start$starts.err")"
      failures=$((failures + 1))
    fi
  done
  echo "$name: reference ${ref_ms} ms; starts killed after$outcomes"
  [ $k -ge "$kills" ] || { echo "FAILED: $name: only $k of $kills starts killed"; failures=$((failures + 1)); }
  "$@" > /dev/null 2> "$tmp/$name.resume.err" ||
    { echo "FAILED: $name resume: $(tail -1 "$tmp/$name.resume.err")"; failures=$((failures + 1)); }
  # shellcheck disable=SC2086
  check "$name resumes to the same bytes" same_tree "$ref" "$dir" $left_out
}

bcn=$models/X/BCN_Epileptic.X
if [ ! -f "$bcn" ]; then
  echo "skipping: $bcn not found (assimp-testmodels)"
  exit 0
fi
start_all=$(now_ms)

# The commands, as arrays in `cmd` (not shell functions: a function started with & is a
# subshell, and killing it would leave the deepcap process it started running).
# synth: 8 frames, 2 cameras, on 2 threads.
synth() { cmd=("$bin" synth --recipe="$here/datasets/cmu_bcn_studio.json" --frames=0:8 \
  --cameras=2 --threads=2 --out="$1"); }
synth "$tmp/synth_ref"
reference synth "${cmd[@]}"
if selected synth; then
  synth "$tmp/synth_run"
  kill_and_resume synth "$tmp/synth_ref" "$tmp/synth_run" "" "${cmd[@]}"
fi
seq=$tmp/synth_ref

# mvbl: both stages on the 8 frames (so that fitting, not loading, fills most of the run), few
# iterations.
mvbl() { cmd=("$bin" mvbl --dataset="$seq" --pose_iterations=10 --deformation_iterations=2 \
  --out="$1"); }
if selected mvbl; then
  mvbl "$tmp/mvbl_ref"
  reference mvbl "${cmd[@]}"
  mvbl "$tmp/mvbl_run"
  kill_and_resume mvbl "$tmp/mvbl_ref" "$tmp/mvbl_run" timings.json "${cmd[@]}"
  check "mvbl leaves no progress file" [ ! -e "$tmp/mvbl_run/mvbl_progress.jsonl" ]
fi

# train: a tiny PoseNet, then a tiny DefNet on it, checkpoints every 2 iterations; the head
# starts at the rest pose (--mean_pose_frames=0: no MVBL fit before training, so that training,
# not preparing, fills most of the run).
tiny=(--iterations=12 --batch=2 --checkpoint_every=2 --threads=2 --seed=3)
posenet() { cmd=("$bin" train --net=posenet --dataset="$seq" --width=4 --input=32 \
  --mean_pose_frames=0 "${tiny[@]}" --out="$1"); }
posenet "$tmp/posenet_ref"
reference posenet "${cmd[@]}"  # DefNet's PoseNet too
if selected posenet; then
  posenet "$tmp/posenet_run"
  kill_and_resume posenet "$tmp/posenet_ref" "$tmp/posenet_run" timing.csv "${cmd[@]}"
fi
defnet() { cmd=("$bin" train --net=defnet --posenet="$tmp/posenet_ref" --dataset="$seq" \
  --graph_nodes=40 --silhouette_scale=0.125 "${tiny[@]}" --out="$1"); }
if selected defnet; then
  defnet "$tmp/defnet_ref"
  reference defnet "${cmd[@]}"
  defnet "$tmp/defnet_run"
  kill_and_resume defnet "$tmp/defnet_ref" "$tmp/defnet_run" timing.csv "${cmd[@]}"
fi

echo "kill_resume_test: $passed passed, $failures failed, $(($(now_ms) - start_all)) ms (seed $seed)"
[ $failures -eq 0 ]
