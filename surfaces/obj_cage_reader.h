// patchlight — surfaces: OBJ polygon meshes as subdivision cages.
//
// Reads the polygon subset of Wavefront OBJ plus OpenSubdiv's regression-shape tag lines, into
// a plain mesh that SubdivisionSurface turns into a limit surface. Nothing here knows a
// subdivision scheme: a Loop-only rule (triangles) is checked when the surface is built.
//
// Grammar accepted (one statement per line, `#` starts a comment):
//   v x y z [w]            a vertex (w is ignored; 6 numbers = x y z r g b, the colour ignored)
//   f a b c ...            a face of ≥ 3 vertices; each corner is v, v/vt, v//vn or v/vt/vn;
//                          indices are 1-based, negative ones count back from the last vertex
//   vt, vn, g, o, s, usemtl, mtllib, l, p     tolerated and ignored
//   t <name> <nint>/<nfloat>/<nstring> ints... floats... strings...
//       crease   ints = vertex pairs (a b, c d, ...), each pair an edge; floats = one
//                sharpness for all pairs or one per pair
//       corner   ints = vertices; floats = one sharpness for all or one per vertex
//       hole     ints = faces
//       interpolateboundary  one int: 0 none, 1 edge and corner, 2 edge only
//       creasemethod         one string: normal | chaikin
//       smoothtriangles      one string: catmark | smooth (Catmull-Clark triangles)
//       facevaryinginterpolateboundary, facevaryingpropagatecorners  tolerated (no UVs here)
//     Indices inside `t` lines are 0-based (OpenSubdiv's convention), unlike `f` lines.
//     Sharpness ≥ 10 is infinitely sharp (OpenSubdiv's Sdc::Crease::SHARPNESS_INFINITE).
//
// Error contract: a reader returns std::nullopt and sets `error` to one line naming the file,
// the line and what was expected, e.g. `cube.obj:12: face vertex index 9 out of range (8
// vertices)`. It never throws for bad input. The mesh it returns is valid: indices in range,
// every face with ≥ 3 distinct vertices, manifold and consistently oriented edges (no edge in
// more than two faces, none twice in the same direction), every crease pair an edge.
#pragma once

#include <glm/vec3.hpp>

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace patchlight {

/// How the limit surface treats boundary vertices (OpenSubdiv's VtxBoundaryInterpolation).
enum class BoundaryInterpolation {
  None,           ///< boundary faces have no limit surface (interpolateboundary 0)
  EdgeOnly,       ///< boundary edges sharp, corners smooth (interpolateboundary 2; the default)
  EdgeAndCorner,  ///< boundary edges sharp and valence-2 corners sharp (interpolateboundary 1)
};

/// How semi-sharp creases decay (OpenSubdiv's CreasingMethod).
enum class CreaseMethod {
  Normal,   ///< uniform: sharpness drops by 1 per level
  Chaikin,  ///< Chaikin's rule, averaging neighbouring sharpness
};

/// One sharp edge of the cage: vertices v0, v1 (0-based) and a sharpness (≥ 10: infinite).
struct CageCrease {
  int v0 = 0;
  int v1 = 0;
  double sharpness = 0.0;
};

/// One sharp vertex of the cage (0-based) and its sharpness.
struct CageCorner {
  int vertex = 0;
  double sharpness = 0.0;
};

/// A polygon cage with subdivision tags, 0-based throughout.
struct ObjCage {
  std::string name;                   ///< display name used in messages (file name)
  std::vector<glm::dvec3> positions;  ///< the `v` lines, in order
  std::vector<int> faceSizes;         ///< vertices per face
  std::vector<int> faceIndices;       ///< all faces' vertex indices, concatenated
  std::vector<int> faceLines;         ///< 1-based source line of each face (for messages)
  std::vector<CageCrease> creases;    ///< `t crease`, one entry per vertex pair
  std::vector<CageCorner> corners;    ///< `t corner`, one entry per vertex
  std::vector<int> holes;             ///< faces without a limit surface
  BoundaryInterpolation boundary = BoundaryInterpolation::EdgeOnly;
  CreaseMethod creaseMethod = CreaseMethod::Normal;
  bool smoothTriangles = false;  ///< Catmull-Clark: OpenSubdiv's TRI_SUB_SMOOTH rule

  int NumVertices() const { return static_cast<int>(positions.size()); }
  int NumFaces() const { return static_cast<int>(faceSizes.size()); }
};

/// Parses OBJ text. `displayName` names the source in error messages.
std::optional<ObjCage> ReadObjCageText(std::string_view text, std::string_view displayName,
                                       std::string& error);

/// Reads an OBJ file; a file that cannot be opened is an error naming the path.
std::optional<ObjCage> ReadObjCageFile(const std::string& path, std::string& error);

}  // namespace patchlight
