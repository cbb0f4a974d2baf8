// patchlight_cad.so, internal: OpenCASCADE's own tessellation of a shape (BRepMesh) with the
// per-node normals its viewer shades with, into patchlight's plain types (surfaces/cad_module.h).
#pragma once

#include "surfaces/cad_module.h"

#include <TopoDS_Shape.hxx>

#include <string>
#include <vector>

namespace patchlight {

/// Tessellates `shape` once per options.deflections entry (each times `modelSize`, the
/// bounding-box diagonal), from a clean shape each time, and appends one CadMeshData per entry
/// to *out. Faces are numbered in TopExp_Explorer order, as the reader numbers them. False and
/// *error (one line) for a deflection that is not a positive finite number.
bool MeshShape(const TopoDS_Shape& shape, double modelSize, const CadMeshOptions& options,
               std::vector<CadMeshData>* out, std::string* error);

}  // namespace patchlight
