#!/usr/bin/env bash
#SBATCH --job-name=patchlight-tiles
#SBATCH --requeue
# One array task renders one region of a GX×GY grid over one big frame:
#
#   task t -> column tx = t mod GX, row ty = t div GX
#   region x in [tx*W/GX, (tx+1)*W/GX), y in [ty*H/GY, (ty+1)*H/GY)   (integer division)
#
# so the regions cover the frame exactly once, also when GX does not divide W. patchlight takes
# every pixel-changing decision from the full camera, so the merged tiles equal the unsplit
# render byte for byte. A tile that exists is complete (written atomically) and is not rendered
# again when the task is requeued or resubmitted.
#
# Parameters (environment; submit.sh sets them): PL_SCENE (required), PL_SIZE (1920x1080),
# PL_GRID=GXxGY (4x4), PL_TILES_DIR (tiles), PL_FRAME (a frame number of an animated scene; empty:
# frame 0), PL_ARGS (more render options, split at spaces), PL_THREADS (the CPUs
# Slurm gave the task), PATCHLIGHT (patchlight). The task number is $SLURM_ARRAY_TASK_ID, or the
# first argument outside Slurm:
#   seq 0 15 | xargs -P 4 -n 1 bash render_tiles.sbatch
set -euo pipefail

task=${SLURM_ARRAY_TASK_ID:-${1:?task number: run as an array job or pass it as the argument}}
: "${PL_SCENE:?PL_SCENE: the scene file to render}"
size=${PL_SIZE:-1920x1080}
grid=${PL_GRID:-4x4}
dir=${PL_TILES_DIR:-tiles}

if [[ ! $size =~ ^([0-9]+)x([0-9]+)$ ]]; then
  echo "render_tiles: PL_SIZE: expected WIDTHxHEIGHT, got '$size'" >&2
  exit 2
fi
w=${BASH_REMATCH[1]} h=${BASH_REMATCH[2]}
if [[ ! $grid =~ ^([1-9][0-9]*)x([1-9][0-9]*)$ ]] || ((BASH_REMATCH[1] > w || BASH_REMATCH[2] > h)); then
  echo "render_tiles: PL_GRID: expected GXxGY with 1 <= GX <= $w and 1 <= GY <= $h, got '$grid'" >&2
  exit 2
fi
gx=${BASH_REMATCH[1]} gy=${BASH_REMATCH[2]}
if ((task >= gx * gy)); then
  echo "render_tiles: task $task is outside the ${gx}x${gy} grid (tasks 0..$((gx * gy - 1)))" >&2
  exit 2
fi
tx=$((task % gx)) ty=$((task / gx))
region="$((tx * w / gx)),$((ty * h / gy)),$(((tx + 1) * w / gx)),$(((ty + 1) * h / gy))"
out=$(printf '%s/tile_%04d.exr' "$dir" "$task")
if [ -s "$out" ]; then
  echo "render_tiles: $out exists, skipped"
  exit 0
fi

frame=()
[ -n "${PL_FRAME:-}" ] && frame=(--frames "$PL_FRAME")
read -r -a more <<<"${PL_ARGS:-}"
mkdir -p "$dir"
exec "${PATCHLIGHT:-patchlight}" render "$PL_SCENE" --size "$size" --region "$region" \
  --threads "${PL_THREADS:-${SLURM_CPUS_PER_TASK:-${SLURM_CPUS_ON_NODE:-0}}}" \
  "${frame[@]}" -o "$out" --quiet "${more[@]}"
