#!/usr/bin/env bash
#SBATCH --job-name=patchlight-merge
#SBATCH --ntasks=1
# Assembles the tiles of render_tiles.sbatch into the full frame. Submitted with
# --dependency=afterok:TILES_JOB, it starts only once every task of the tile array succeeded.
# patchlight merge refuses missing pixels, overlapping tiles whose pixels differ and tiles of
# different frames, so a wrong set of tiles fails this job instead of writing a wrong image.
#
# Parameters (environment; submit.sh sets them): PL_TILES_DIR (tiles), PL_MERGED (full.exr),
# PATCHLIGHT (patchlight).
set -euo pipefail

dir=${PL_TILES_DIR:-tiles}
shopt -s nullglob
tiles=("$dir"/tile_*.exr)
if [ ${#tiles[@]} -eq 0 ]; then
  echo "merge_tiles: no tiles in $dir/ (expected tile_NNNN.exr from render_tiles.sbatch)" >&2
  exit 2
fi
exec "${PATCHLIGHT:-patchlight}" merge -o "${PL_MERGED:-full.exr}" "${tiles[@]}"
