// patchlight — surfaces: a control cage in OpenSubdiv's terms. Internal to
// subdivision_surface.cpp (not installed; OpenSubdiv types appear here).
#pragma once

#include "surfaces/obj_cage_reader.h"
#include "surfaces/subdivision_surface.h"

#include <opensubdiv/far/topologyRefiner.h>

#include <memory>
#include <string>

namespace patchlight::detail {

/// SubdivisionSurface::Create's checks of its input: the approximation levels, the faces (what
/// the reader guarantees, checked again for cages built in code, since OpenSubdiv does not check
/// indices; Loop takes triangles only; Bfr bounds the face size) and the crease, corner and
/// hole tags. False with `name: ...` (or `name:line: ...` for a face) in `error`.
bool CheckCage(const ObjCage& cage, const SubdivisionOptions& options, const std::string& name,
               std::string& error);

/// The base cage → a Far::TopologyRefiner (unrefined); null if OpenSubdiv rejects the topology.
std::unique_ptr<OpenSubdiv::Far::TopologyRefiner> CreateRefiner(const ObjCage& cage,
                                                                SubdivisionScheme scheme);

}  // namespace patchlight::detail
