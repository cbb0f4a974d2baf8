#!/usr/bin/env bash
#SBATCH --job-name=patchlight-frames
#SBATCH --requeue
# One array task renders one chunk of the frames of an animated scene:
#
#   task i renders frames FIRST + i*CHUNK*STEP ... (CHUNK frames, STEP apart, at most LAST)
#
# to the output pattern, whose run of '#' is the zero-padded frame number. --skip-existing makes a
# requeued or resubmitted task render only the frames that are missing (patchlight writes each
# file atomically, so a file that exists is complete).
#
# Parameters (environment; submit.sh sets them): PL_SCENE (required), PL_FRAMES=A-B[:STEP]
# (0-99), PL_CHUNK (10), PL_FRAMES_OUT (frames/frame.####.exr), PL_SIZE (1920x1080), PL_ARGS
# (more render options, split at spaces), PL_THREADS (the CPUs Slurm gave the task), PATCHLIGHT
# (patchlight). The task number is $SLURM_ARRAY_TASK_ID, or the first argument outside Slurm:
#   seq 0 9 | xargs -P 4 -n 1 bash render_frames.sbatch
set -euo pipefail

task=${SLURM_ARRAY_TASK_ID:-${1:?task number: run as an array job or pass it as the argument}}
: "${PL_SCENE:?PL_SCENE: the scene file to render}"
frames=${PL_FRAMES:-0-99}
chunk=${PL_CHUNK:-10}
pattern=${PL_FRAMES_OUT:-frames/frame.####.exr}

# A-B[:STEP] -> first, last, step.
if [[ ! $frames =~ ^([0-9]+)-([0-9]+)(:([0-9]+))?$ ]]; then
  echo "render_frames: PL_FRAMES: expected A-B or A-B:STEP, got '$frames'" >&2
  exit 2
fi
first=${BASH_REMATCH[1]} last=${BASH_REMATCH[2]} step=${BASH_REMATCH[4]:-1}
a=$((first + task * chunk * step))
b=$((a + (chunk - 1) * step))
((b > last)) && b=$last
if ((a > last)); then
  echo "render_frames: task $task starts at frame $a, past the last frame $last" >&2
  exit 2
fi
range="$a-$b"
((step != 1)) && range+=":$step"

read -r -a more <<<"${PL_ARGS:-}"
mkdir -p "$(dirname "$pattern")"
exec "${PATCHLIGHT:-patchlight}" render "$PL_SCENE" --size "${PL_SIZE:-1920x1080}" \
  --threads "${PL_THREADS:-${SLURM_CPUS_PER_TASK:-${SLURM_CPUS_ON_NODE:-0}}}" \
  --frames "$range" --skip-existing -o "$pattern" --quiet "${more[@]}"
