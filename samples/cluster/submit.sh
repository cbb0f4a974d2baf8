#!/usr/bin/env bash
# Submits patchlight work to Slurm: a job array over the frames of an animated scene, a job array
# over a region grid of one big frame, and a merge job that runs once every tile succeeded
# (--dependency=afterok on the tile array). See README.md in this folder.
#
#   submit.sh --scene turntable.json [--out DIR] [--size 3840x2160] [--frames 0-239] [--chunk 8]
#             [--grid 8x8] [--frame N] [--args "--spp 64 --seed 1"] [--no-frames] [--no-tiles]
#             [--max-parallel N] [--patchlight PATH] [-- SBATCH-OPTIONS...]
#
# Every option has an environment default (PL_SCENE, PL_OUT, PL_SIZE, PL_FRAMES, PL_CHUNK,
# PL_GRID, PL_FRAME, PL_ARGS, PATCHLIGHT). Options after -- go to every sbatch call (partition,
# account, time limit, --cpus-per-task). Prints one line per job: "frames JOBID", "tiles JOBID",
# "merge JOBID".
set -euo pipefail

here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
scene=${PL_SCENE:-}
out=${PL_OUT:-.}
size=${PL_SIZE:-1920x1080}
frames=${PL_FRAMES:-0-99}
chunk=${PL_CHUNK:-10}
grid=${PL_GRID:-4x4}
frame=${PL_FRAME:-}
args=${PL_ARGS:-}
program=${PATCHLIGHT:-patchlight}
do_frames=1 do_tiles=1 throttle=""
sbatch_opts=()

usage() {
  sed -n '2,/^set -euo/p' "${BASH_SOURCE[0]}" | sed '$d; s/^# \{0,1\}//' >&2
  exit 2
}
fail() {
  echo "submit.sh: $*" >&2
  exit 2
}

while [ $# -gt 0 ]; do
  case "$1" in
    --scene) scene=${2:?}; shift ;;
    --out) out=${2:?}; shift ;;
    --size) size=${2:?}; shift ;;
    --frames) frames=${2:?}; shift ;;
    --chunk) chunk=${2:?}; shift ;;
    --grid) grid=${2:?}; shift ;;
    --frame) frame=${2:?}; shift ;;
    --args) args=${2?}; shift ;;
    --no-frames) do_frames=0 ;;
    --no-tiles) do_tiles=0 ;;
    --max-parallel) throttle="%${2:?}"; shift ;;
    --patchlight) program=${2:?}; shift ;;
    --) shift; sbatch_opts=("$@"); break ;;
    -h | --help) usage ;;
    *) fail "unknown option '$1' (see --help)" ;;
  esac
  shift
done

[ -n "$scene" ] || fail "--scene: the scene file to render is required"
[ -f "$scene" ] || fail "--scene: no such file: $scene"
[[ $frames =~ ^([0-9]+)-([0-9]+)(:([1-9][0-9]*))?$ ]] && ((BASH_REMATCH[1] <= BASH_REMATCH[2])) ||
  fail "--frames: expected A-B or A-B:STEP with A <= B, got '$frames'"
nframes=$(((BASH_REMATCH[2] - BASH_REMATCH[1]) / ${BASH_REMATCH[4]:-1} + 1))
[[ $chunk =~ ^[1-9][0-9]*$ ]] || fail "--chunk: expected a positive number of frames, got '$chunk'"
[[ $size =~ ^([1-9][0-9]*)x([1-9][0-9]*)$ ]] || fail "--size: expected WIDTHxHEIGHT, got '$size'"
width=${BASH_REMATCH[1]} height=${BASH_REMATCH[2]}
[[ $grid =~ ^([1-9][0-9]*)x([1-9][0-9]*)$ ]] && ((BASH_REMATCH[1] <= width && BASH_REMATCH[2] <= height)) ||
  fail "--grid: expected GXxGY with GX <= $width and GY <= $height (one pixel per region at least), got '$grid'"
ntiles=$((BASH_REMATCH[1] * BASH_REMATCH[2]))

# The jobs run in the output directory, so every path they are given is made absolute here.
mkdir -p "$out/logs"
out=$(cd "$out" && pwd)
scene=$(cd "$(dirname "$scene")" && pwd)/$(basename "$scene")
[[ $program == */* ]] && program=$(cd "$(dirname "$program")" && pwd)/$(basename "$program")

export PL_SCENE=$scene PL_SIZE=$size PL_FRAMES=$frames PL_CHUNK=$chunk PL_GRID=$grid
export PL_FRAME=$frame PL_ARGS=$args PATCHLIGHT=$program
export PL_FRAMES_OUT=${PL_FRAMES_OUT:-frames/frame.####.exr}
export PL_TILES_DIR=${PL_TILES_DIR:-tiles} PL_MERGED=${PL_MERGED:-full.exr}

common=(--parsable --export=ALL --chdir="$out" "${sbatch_opts[@]}")
if ((do_frames)); then
  id=$(sbatch "${common[@]}" --array="0-$(((nframes + chunk - 1) / chunk - 1))$throttle" \
    --output="$out/logs/%x_%A_%a.out" "$here/render_frames.sbatch")
  echo "frames ${id%%;*}"
fi
if ((do_tiles)); then
  id=$(sbatch "${common[@]}" --array="0-$((ntiles - 1))$throttle" \
    --output="$out/logs/%x_%A_%a.out" "$here/render_tiles.sbatch")
  id=${id%%;*}
  echo "tiles $id"
  # If a tile fails for good, the merge can never run: cancel it rather than leave it pending.
  id=$(sbatch "${common[@]}" --dependency="afterok:$id" --kill-on-invalid-dep=yes \
    --output="$out/logs/%x_%j.out" "$here/merge_tiles.sbatch")
  echo "merge ${id%%;*}"
fi
