// patchlight — the command line: one frame rendered by every rank of an MPI job, each computing
// a share of the tiles, rank 0 assembling the image.
//
// Every rank has read the scene itself and renders the same options; tiles are assigned by
// SharedWork (interleaved or dynamic). Each rank sends rank 0 the pixels (and AOVs) of its own
// tiles; rank 0 pastes them into its image, then applies what needs every tile: the Depth mode's
// normalization over the smallest and largest depth of all ranks, the Error mode's maximum over
// all ranks. A tile's pixels depend only on the scene, the options and the tile (sample
// positions hash pixel, sample and seed; each tile samples its own filter margin), so rank 0's
// image equals one process's render bit for bit, for any number of ranks and either assignment.
#pragma once

#include "render/renderer.h"
#include "samples/mpi_session.h"

#include <cstdint>
#include <string>
#include <vector>

namespace patchlight {

/// What one rank spent on a shared frame: the fixed cost every rank pays (start-up, reading the
/// scene, dicing every patch) and its share of the work, for scaling studies.
struct RankCost {
  double startSeconds = 0.0;     ///< MPI start-up (MpiSession::StartSeconds)
  double loadSeconds = 0.0;      ///< reading and resolving the scene, before the render
  double diceSeconds = 0.0;      ///< RenderStats::diceSeconds (the patches its tiles need)
  double tilesSeconds = 0.0;     ///< wall time of this rank's tile pass
  double assembleSeconds = 0.0;  ///< packing, sending (or receiving and pasting) tiles
  int threads = 0;               ///< this rank's thread pool (RenderStats::threads)
  int tiles = 0;                 ///< tiles this rank computed
  int64_t bytesSent = 0;         ///< bytes this rank sent rank 0 (0 on rank 0)
};

/// The result of a shared frame.
struct SharedRender {
  /// Rank 0: the whole frame, as Render gives it. Other ranks: only their own tiles (never to be
  /// written). Width 0 when the render failed on any rank.
  RenderResult result;
  /// Rank 0: every rank's cost, by rank. Other ranks: their own only.
  std::vector<RankCost> costs;
};

/// Renders `scene` with `options` on every rank of `session` (a collective). On failure on any
/// rank, every rank's result is empty and *error is one line: on rank 0 the first failing rank's
/// message (Render's, the same on every rank for bad options).
SharedRender RenderSharedTiles(MpiSession& session, const Scene& scene,
                               const RenderOptions& options, WorkAssignment assignment,
                               double loadSeconds, std::string* error);

/// One line per rank for stderr: "patchlight: rank R/N: P threads, start … s, load … s, dice … s,
/// T tiles in … s, assemble … s, sent B bytes".
std::string DescribeRankCosts(const std::vector<RankCost>& costs);

}  // namespace patchlight
