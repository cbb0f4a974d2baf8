// patchlight_cad.so, internal: STEP and IGES files through OpenCASCADE's XDE (Extended Data
// Exchange), which keeps what the plain readers drop: the assembly tree with its placements,
// the names of parts and instances, and colours. Included by the module's sources only.
//
// Colour precedence, as OpenCASCADE's own presentation and mesh writers apply it
// (XCAFPrs_DocumentExplorer, RWMesh_FaceIterator):
//  1. the face's own colour (a sub-shape label of its part);
//  2. else the colour of the nearest sub-shape of the part that holds the face (a shell, then a
//     solid, then a compound);
//  3. else its occurrence's colour: the instance's, else the part's, else the nearest coloured
//     assembly's above it (deeper levels win; an instance over what it refers to).
// At each label a surface colour wins over a generic one; curve colours are ignored.
// Instance colours on sub-assembly components seen through one particular upper occurrence
// (STEP's SHUO) and layer colours are not read.
#pragma once

#include "surfaces/cad_module.h"

#include <TopoDS_Face.hxx>
#include <TopoDS_Shape.hxx>

#include <optional>
#include <string>
#include <vector>

namespace patchlight::cad {

/// One face to convert, placed: the locations of every assembly level above it are applied.
struct ModelFace {
  TopoDS_Face face;
  int part = 0;                    ///< its entry in CadModelData::parts
  std::optional<glm::vec3> color;  ///< linear RGB, by the precedence above
};

/// Reads a STEP (`step` true) or IGES file through XDE. Fills out.format, fileUnits, unitScale
/// and parts; `faces` gets every face in model order (parts in the assembly's depth-first
/// order, faces in TopExp_Explorer order within a part) and `shape` a compound of the placed
/// parts (for the bounds). False with a one-line *error (without the path) on failure.
bool ReadXdeFile(const std::string& path, bool step, CadModelData& out,
                 std::vector<ModelFace>& faces, TopoDS_Shape& shape, std::string& error);

}  // namespace patchlight::cad
