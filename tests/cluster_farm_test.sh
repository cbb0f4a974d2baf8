#!/usr/bin/env bash
# The job scripts of samples/cluster end to end, held to the contract that any split of the
# work gives the bytes of the unsplit run:
#   - the frame array (chunks of frames per task) writes the same files as one serial
#     `render --frames` over the whole range;
#   - the region grid merged by the dependent merge job equals one unsplit `render`;
#   - (local mode) a second run after a lost frame and a lost tile renders only those again
#     (the other files keep their inode and time: written once, never replaced) and gives the
#     same bytes. Slurm runs the same scripts, so that run is not repeated under it.
#
#   cluster_farm_test.sh slurm PATCHLIGHT SCRATCH   on a one-node Slurm on 127.0.0.1
#   cluster_farm_test.sh local PATCHLIGHT SCRATCH   the same scripts under xargs -P, no scheduler
#
# In slurm mode the daemons (munged, slurmctld, slurmd; samples/cluster/local_slurm.sh) run from
# SCRATCH and are stopped by their process ids on every exit. If they cannot start, the test
# says why and exits 77, which ctest reports as skipped.
set -euo pipefail

mode=${1:?mode: slurm or local}
program=${2:?the patchlight program}
scratch=${3:?a scratch directory in the build tree}
# The jobs run in their own directory: the program by its absolute path.
[[ $program == */* ]] && program=$(cd "$(dirname "$program")" && pwd)/$(basename "$program")
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
cluster=$here/../samples/cluster
scene=$here/../samples/scenes/turntable_teapot.json
skip=77

# A small job that still exercises the edges: 97x61 is divided unevenly by the 2x2 grid (tiles
# of 48 and 49 columns, 30 and 31 rows), and 5 frames in chunks of 2 leave a last chunk of 1.
# Frames as PNG, tiles and their merge as EXR (data windows), so both writers are held to it.
# Few processes: the merge reads its tiles through OpenImageIO, whose loading is most of its run
# time (writing EXR loads only OpenEXR).
export PL_SIZE=97x61 PL_GRID=2x2 PL_FRAMES=0-4 PL_CHUNK=2 PL_FRAME=3 PL_ARGS="--spp 4"
export PL_FRAMES_OUT=frames/frame.####.png
frame_files=(frame.0000.png frame.0001.png frame.0002.png frame.0003.png frame.0004.png)
ntiles=4 nchunks=3

# Same bytes, EXR included: the EXR writer stamps no time of writing (DateTime is
# $SOURCE_DATE_EPOCH or the epoch), so two writes of one image are the same file.
same_exr_bytes() {
  cmp -s "$1" "$2"
}

fail() {
  echo "FAIL: $*" >&2
  exit 1
}

# On every exit: the reference renders if they still run, and the daemons (by their pids).
ref_frames="" ref_full=""
cleanup() {
  local p
  for p in $ref_frames $ref_full; do kill "$p" 2>/dev/null || true; done
  if declare -F local_slurm_stop >/dev/null; then local_slurm_stop "$scratch/slurm"; fi
}
trap cleanup EXIT
# A signal (ctest's timeout, ^C) ends the script through exit, so the EXIT trap runs too.
trap 'exit 129' HUP
trap 'exit 130' INT
trap 'exit 143' TERM

mkdir -p "$scratch"
scratch=$(cd "$scratch" && pwd -P)
[ "$scratch" != / ] || fail "the scratch directory may not be /"
if [ "$mode" = slurm ]; then
  # shellcheck source=../samples/cluster/local_slurm.sh
  source "$cluster/local_slurm.sh"
  local_slurm_stop "$scratch/slurm"  # what a killed earlier run may have left
fi
rm -rf "${scratch:?}"/*
out=$scratch/jobs
mkdir -p "$out" "$scratch/ref/frames"

# The references, rendered while the daemons start: one process for the whole frame range, one
# for the whole frame of the tiles.
read -r -a more <<<"$PL_ARGS"
"$program" render "$scene" --size "$PL_SIZE" --frames "$PL_FRAMES" "${more[@]}" --quiet \
  -o "$scratch/ref/$PL_FRAMES_OUT" &
ref_frames=$!
"$program" render "$scene" --size "$PL_SIZE" --frames "$PL_FRAME" "${more[@]}" --quiet \
  -o "$scratch/ref/full.exr" &
ref_full=$!

if [ "$mode" = slurm ]; then
  if ! local_slurm_start "$scratch/slurm"; then
    echo "SKIPPED: a one-node Slurm could not be started on 127.0.0.1 (reasons above)"
    wait "$ref_frames" "$ref_full"
    exit $skip
  fi
fi
wait $ref_frames || fail "serial render of the frames $PL_FRAMES"
wait $ref_full || fail "unsplit render of frame $PL_FRAME"
ref_frames="" ref_full=""

# Prints the job logs and, under Slurm, the state of every job and the daemons' last words.
diagnose() {
  tail -n 5 "$out"/logs/* 2>/dev/null | sed 's/^/  /' >&2 || true
  if [ "$mode" = slurm ]; then
    scontrol -o show job 2>/dev/null |
      sed -E 's/^(JobId=[0-9]+) .*(JobName=[^ ]+) .*(JobState=[A-Z_]+) .*/  \1 \2 \3/' >&2
    tail -n 5 "$scratch/slurm/log/"slurm*.log | sed 's/^/  /' >&2
  fi
}

# Runs the frames and tiles arrays and the merge: through submit.sh and Slurm, waiting for
# every job with a time limit, or through the same job scripts under xargs.
run_jobs() {
  if [ "$mode" = slurm ]; then
    local ids
    ids=$("$cluster/submit.sh" --scene "$scene" --out "$out" --patchlight "$program") ||
      fail "submit.sh"
    local jobs
    jobs=$(awk '{ print $2 }' <<<"$ids" | paste -sd,)
    [ "$(wc -l <<<"$ids")" -eq 3 ] || fail "submit.sh printed '$ids', expected three jobs"
    local deadline=$((SECONDS + 60))
    while [ -n "$(squeue -h -j "$jobs" -o %i 2>/dev/null)" ]; do
      if ((SECONDS > deadline)); then
        diagnose
        fail "jobs $jobs not finished after 60 s"
      fi
      sleep 0.5
    done
    # Every array task and the merge ended COMPLETED (exit 0); a job missing from scontrol's
    # list, or any other state, fails.
    local states expected=$((nchunks + ntiles + 1))
    states=$(scontrol -o show job | grep -E "(ArrayJobId|JobId)=(${jobs//,/|}) " |
      grep -o 'JobState=[A-Z_]*' | sort | uniq -c | awk '{ print $2 "x" $1 }' | paste -sd' ')
    [ "$states" = "JobState=COMPLETEDx$expected" ] || {
      diagnose
      fail "job states: $states (expected $nchunks frame chunks, $ntiles tiles and the merge COMPLETED)"
    }
  else
    (cd "$out" && export PL_SCENE=$scene PATCHLIGHT=$program &&
      seq 0 $((nchunks - 1)) | xargs -P 2 -n 1 bash "$cluster/render_frames.sbatch" &&
      seq 0 $((ntiles - 1)) | xargs -P 2 -n 1 bash "$cluster/render_tiles.sbatch" >/dev/null &&
      bash "$cluster/merge_tiles.sbatch") || {
      diagnose
      fail "the job scripts under xargs"
    }
  fi
}

# The split outputs equal the references byte for byte, and nothing else was written.
check_outputs() {
  local f
  for f in "${frame_files[@]}"; do
    cmp "$scratch/ref/frames/$f" "$out/frames/$f" || fail "frames/$f differs from the serial render"
  done
  [ "$(ls "$out/frames" | wc -l)" -eq ${#frame_files[@]} ] ||
    fail "frames/ holds $(ls "$out/frames" | paste -sd' '), expected ${frame_files[*]}"
  [ "$(ls "$out/tiles" | wc -l)" -eq $ntiles ] || fail "tiles/ holds $(ls "$out/tiles" | wc -l) files"
  same_exr_bytes "$scratch/ref/full.exr" "$out/full.exr" || fail "the merged tiles differ from the unsplit render"
}

run_jobs
check_outputs
echo "$mode: ${#frame_files[@]} frames and $ntiles merged tiles identical to the unsplit runs"
if [ "$mode" = slurm ]; then
  echo PASS
  exit 0
fi

# A lost frame and a lost tile (as after a node failure): the resubmission renders those two
# again, leaves every other frame and tile alone (same inode and time), and merges the same image.
inode() { stat -c '%i %y' "$1"; }
kept_frame=$(inode "$out/frames/frame.0000.png")
kept_tile=$(inode "$out/tiles/tile_0000.exr")
rm "$out/frames/frame.0003.png" "$out/tiles/tile_0002.exr" "$out/full.exr"
run_jobs
check_outputs
[ "$(inode "$out/frames/frame.0000.png")" = "$kept_frame" ] ||
  fail "frames/frame.0000.png was written again; only the missing frame should be"
[ "$(inode "$out/tiles/tile_0000.exr")" = "$kept_tile" ] ||
  fail "tiles/tile_0000.exr was written again; only the missing tile should be"
echo "second run: only the lost frame and tile rendered again, same bytes"
echo PASS
