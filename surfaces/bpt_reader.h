// patchlight — surfaces: the .bpt Bézier patch text format.
//
// Format: the first line is the patch count; each patch is a line `degU degV` (each 1..15)
// followed by (degU+1)·(degV+1) point lines, u varying fastest (a block of degU+1 lines is a
// row of constant v: P[i][j], i = row, j = column). A point line is `x y z` (polynomial) or
// `x y z w` (rational: Cartesian coordinates and a positive weight, not premultiplied); a patch
// is all one or all the other. Blank lines are skipped anywhere. Nothing else may follow the
// last patch.
//
// Error contract (OpenImageIO style): on failure the functions return nullptr and, if `error`
// is not null, set it to one line `<name>:<line>: <what was expected, what was found>`. They
// never throw for bad input and never allocate from a declared count before its data is read.
#pragma once

#include "surfaces/bezier_patch.h"

#include <memory>
#include <string>
#include <string_view>

namespace patchlight {

/// The most patches a .bpt file may declare (a documented limit: a larger count is almost
/// surely a corrupt header; the teapot has 32).
inline constexpr long long kMaxBptPatches = 1000000;

/// Parses .bpt text; `displayName` names the source in error messages (e.g. the file name or
/// "builtin:teapot").
std::shared_ptr<BezierPatchSet> ReadBptText(std::string_view text, const std::string& displayName,
                                            std::string* error);

/// Reads and parses a .bpt file; errors name `path` as given.
std::shared_ptr<BezierPatchSet> ReadBptFile(const std::string& path, std::string* error);

}  // namespace patchlight
