// patchlight — surfaces: CAD files (STEP, IGES, BREP) as trimmed Bézier patches.
//
// Principles:
//  - OpenCASCADE reads the file inside patchlight_cad.so (surfaces/cad_module.h), loaded on the
//    first call, so programs that never open a CAD file never load it.
//  - Every face becomes the exact rational Bézier patches of its surface (knot insertion on the
//    module's B-spline pieces), each with the exact map from its (s,t) to the face's native
//    (U,V), and one TrimDomain built from the face's wires in that (U,V). Faces without an exact
//    rational form are approximated within CadReadOptions::approximationTolerance of the model
//    size and counted; faces that cannot be converted at all are listed with their reason.
//  - A REVERSED face is mirrored in s (patch and map together), so N = dPdu × dPdv points the
//    way the face's orientation says.
//  - Parts, names and colours come from OpenCASCADE's XDE (STEP, IGES; surfaces/cad/cad_xde.h):
//    every face knows its part occurrence and its colour. A model with coloured faces is also
//    split into one patch set per colour (CadModel::colorGroups), so a renderer can give each
//    its material; faces without a colour form a group of their own.
//  - Errors follow the readers' contract: null / nullopt and one line naming the file.
#pragma once

#include "surfaces/cad_module.h"
#include "surfaces/trim_patch_set.h"

#include <glm/vec3.hpp>

#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace patchlight {

/// Joints of a face's loop within this of each other (relative to the face's UV diagonal), or
/// within their vertex's tolerance mapped to (U,V) (CadTrimEdge::endTolerance), are closed
/// exactly (OpenCASCADE's pcurves meet within the vertex tolerance, not bit for bit); joints
/// farther apart make the face fail.
inline constexpr double kCadJointTolerance = 1e-6;

/// What one converted face became.
struct CadFaceSummary {
  int index = 0;                   ///< the face's position in OpenCASCADE's face order
  int part = 0;                    ///< its entry in CadModel::parts
  std::optional<glm::vec3> color;  ///< linear RGB, unset if the file gives the face none
  std::string surfaceType;
  bool reversed = false;
  bool approximated = false;
  int firstPatch = 0, numPatches = 0;
  int numLoops = 0, numHoles = 0;
  int numEdges = 0;  ///< edge uses in its loops: a seam, walked twice, counts twice
  int numSeamEdges = 0, numDegeneratedEdges = 0;  ///< edge uses, as numEdges
  ParamBox domain;                                ///< native (U,V) bounds
};

/// The patches of one colour.
struct CadColorGroup {
  std::optional<glm::vec3> color;  ///< linear RGB; unset for the faces without a colour
  std::shared_ptr<const TrimmedPatchSet> surface;
  int numFaces = 0;
};

/// A CAD file read into patches and trims.
struct CadModel {
  std::shared_ptr<const TrimmedPatchSet> surface;
  std::vector<int> patchFace;  ///< per patch, its entry in faces
  std::vector<CadFaceSummary> faces;
  std::vector<CadFailure> failures;  ///< faces not in `surface`, with the reason
  std::vector<CadPart> parts;        ///< part occurrences (one unnamed part for BREP)
  /// Empty when no face has a colour; else one group per distinct colour, in order of first
  /// appearance, together holding every patch of `surface` once.
  std::vector<CadColorGroup> colorGroups;
  std::string format, units, fileUnits;
  double unitScale = 1.0;  ///< model units per file unit (0: the file's unit is not known)
  int numFaces = 0;        ///< in the file, converted or not
  Bounds3 bounds;
  double approximationTolerance = 0.0;  ///< absolute, model units
  double maxApproximationError = 0.0;   ///< over the approximated faces
  double maxJointGap = 0.0;             ///< largest loop joint closed, relative to the face's UV

  int NumApproximated() const;
  /// Faces per surface type, e.g. {"cone": 2, "plane": 4}.
  std::map<std::string, int> FacesByType() const;
};

/// True for the extensions the CAD reader takes (.step .stp .iges .igs .brep, any case).
bool IsCadFileName(const std::string& path);

/// Reads a CAD file. On failure returns nullopt and sets *error to one line naming the file.
/// Faces that fail are in CadModel::failures; if every face fails, that is an error.
std::optional<CadModel> ReadCadFile(const std::string& path, const CadReadOptions& options,
                                    std::string* error);

/// One line for `info` and the program's messages, e.g. "STEP, 10 faces (4 plane, 3 torus,
/// 2 cone, 1 cylinder), 6 reversed, 13 loops (3 holes), 0 approximated, mm".
std::string DescribeCadModel(const CadModel& model);

}  // namespace patchlight
