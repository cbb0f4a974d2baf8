// patchlight — surfaces: the OpenCASCADE module's interface. OpenCASCADE's STEP, IGES and BREP
// readers pull in some thirty toolkits whose loading would slow every program start, so no
// patchlight program links them: what reads CAD files lives in a separate shared object,
// patchlight_cad.so (surfaces/cad/cad_module_impl.cpp), which surfaces/cad_reader.cpp loads
// with dlopen when a CAD file is opened.
//
// The two sides share this header only. The module exports one C function, kCadModuleEntry,
// which stores the kCadModuleVersion it was built with and returns its CadModule (owned by the
// module, alive until the process ends). The module hands back patchlight's own plain types
// (B-spline surfaces, trim B-splines, axis maps, strings and counts), never an OpenCASCADE type;
// building Bézier patches and trim domains from them is the loader's job, so the module links
// no patchlight archive. Both sides are built from the same sources with the same compiler, so
// the C++ types below may cross.
//
// Parameters: every face keeps its native (U,V), the parameters of OpenCASCADE's surface, in
// which its pcurves (the trim loops) live. A face's surface is converted into one or more
// B-spline pieces; each knot span of a piece has an AxisMap from the span's local parameter
// s ∈ [0,1] to native U (resp. V), so the Bézier patch cut from the span maps exactly onto the
// face's domain (surfaces/trim_map.h).
//
// Where the loader looks, in order (the first existing file wins), as for patchlight_oiio.so:
//   1. $PATCHLIGHT_CAD_MODULE, the path of the .so (if set, nothing else is tried);
//   2. the folder of the running program (/proc/self/exe): the build tree;
//   3. <program folder>/../<libdir>/patchlight/: an installed tree;
//   4. the compiled-in install folder, CMAKE_INSTALL_FULL_LIBDIR/patchlight.
//
// Threading: loading is thread-safe (std::call_once); Read may be called from any thread, one
// call at a time (OpenCASCADE's translators share static state).
#pragma once

#include "surfaces/bspline.h"
#include "surfaces/trim_curve.h"
#include "surfaces/trim_map.h"

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace patchlight {

/// Bumped whenever CadModule or the types it passes change.
inline constexpr int kCadModuleVersion = 4;
/// The module's file name.
inline constexpr const char* kCadModuleFile = "patchlight_cad.so";
/// Its one exported symbol: extern "C" CadModule* patchlight_cad_module(int* version).
inline constexpr const char* kCadModuleEntry = "patchlight_cad_module";
/// The environment variable naming the module's path.
inline constexpr const char* kCadModuleEnv = "PATCHLIGHT_CAD_MODULE";

/// How to read a CAD file.
struct CadReadOptions {
  /// Faces that have no exact rational form (offset and other surfaces) are approximated by
  /// B-splines within this distance, relative to the model's bounding-box diagonal.
  double approximationTolerance = 1e-6;
};

/// The map of one knot span of a converted piece onto the face's native parameter.
struct CadSpanMap {
  double knot0 = 0.0, knot1 = 1.0;  ///< the span in the piece's knots
  AxisMap map;                      ///< local s ∈ [0,1] of the span → native parameter
};

/// One B-spline piece of a face (a face spanning more than one period has several).
struct CadSurfacePiece {
  BSplineSurface surface;          ///< in model space: the face's location is applied
  std::vector<CadSpanMap> uSpans;  ///< one per non-empty u knot span, increasing
  std::vector<CadSpanMap> vSpans;  ///< one per non-empty v knot span, increasing
};

/// One edge of a loop: its pcurve as a B-spline in native (U,V), walked from t0 to t1.
struct CadTrimEdge {
  TrimBSpline curve;
  double t0 = 0.0, t1 = 1.0;  ///< t0 > t1 walks it backwards (a reversed edge)
  bool seam = false;          ///< the edge lies on the face's seam (occurs twice in the wire)
  bool degenerated = false;   ///< a pole: no 3-D curve, an iso-line in (U,V)
  /// How far in (U,V) the next edge of the loop may start from this one's end and still meet
  /// it: twice the tolerance of their shared vertex (each pcurve end lies within it of the
  /// vertex) mapped to (U,V) through the surface there; 0 where it is not known.
  double endTolerance = 0.0;
};

/// One wire of a face.
struct CadTrimLoop {
  bool outer = false;  ///< the face's outer wire (counter-clockwise); holes run clockwise
  std::vector<CadTrimEdge> edges;
};

/// One face, converted.
struct CadFace {
  int index = 0;  ///< in model order (CadModelData::parts, then TopExp_Explorer), from 0
  int part = 0;   ///< its entry in CadModelData::parts
  /// Linear RGB, by XDE's precedence (cad_xde.h): the face's own colour, else that of the
  /// sub-shape (shell, solid) holding it, else its part occurrence's. Unset: no colour.
  std::optional<glm::vec3> color;
  std::string surfaceType;  ///< "plane", "cylinder", "cone", "sphere", "torus", "bspline", ...
  bool reversed = false;    ///< REVERSED face: its normal is −(dP/du × dP/dv)
  bool approximated = false;
  double approximationError = 0.0;  ///< the approximation's max error (model units)
  ParamBox domain;                  ///< UV bounds of the face (native)
  std::vector<CadSurfacePiece> pieces;
  std::vector<CadTrimLoop> loops;
};

/// A face that could not be converted, and why.
struct CadFailure {
  int face = 0;
  std::string surfaceType;
  std::string reason;
};

/// One occurrence of a part: a leaf of the file's assembly tree, placed by the locations of
/// every assembly above it (already applied to its faces).
struct CadPart {
  std::string name;  ///< the part's own name (its prototype's), "" if the file gives none
  /// The names of the instances from the root down to this one, joined by '/' (the instance's
  /// name, else the name of what it refers to, else "#k" for its position among its siblings).
  std::string path;
  int prototype = 0;  ///< occurrences of the same part share this number (from 0)
  /// Linear RGB of the occurrence: its instance's colour, else its part's, else that of the
  /// nearest coloured assembly above it (surface colour before generic colour at each level).
  std::optional<glm::vec3> color;
  int numFaces = 0;  ///< faces of the part, converted or not
};

/// What the module read from one file.
struct CadModelData {
  std::string format;     ///< "STEP", "IGES" or "BREP"
  std::string units;      ///< the length unit the geometry is in ("mm": OpenCASCADE converts)
  std::string fileUnits;  ///< the unit the file declared, where the format says ("" if none)
  /// Model units per file unit, the scale OpenCASCADE applied on reading (1 for mm files and
  /// for BREP, which has no unit); 0 where the file's unit is not known.
  double unitScale = 1.0;
  std::vector<CadPart> parts;  ///< at least one; BREP files hold one unnamed part
  int numFaces = 0;            ///< faces in the shape, converted or not
  std::vector<CadFace> faces;
  std::vector<CadFailure> failures;
  Bounds3 bounds;  ///< of the shape, from OpenCASCADE (model units)
};

/// How to tessellate a CAD file with OpenCASCADE's own mesher (BRepMesh_IncrementalMesh), as
/// its viewers do.
struct CadMeshOptions {
  /// Linear deflections (chord-to-surface distance), each relative to the model's bounding-box
  /// diagonal; one mesh per entry, each from a clean shape.
  std::vector<double> deflections{1e-3};
  /// Angular deflection (rad) between consecutive segments: OpenCASCADE's default.
  double angularDeflection = 0.5;
};

/// One face's triangulation, in model space (the face's location applied).
struct CadFaceMesh {
  int face = 0;                       ///< CadFace::index (TopExp_Explorer order)
  std::vector<glm::dvec3> positions;  ///< per node
  std::vector<glm::dvec3> normals;    ///< per node, unit, as OpenCASCADE's viewer computes them
  std::vector<glm::dvec2> uv;         ///< per node, the face's native (U,V)
  std::vector<std::array<std::uint32_t, 3>> triangles;  ///< counter-clockwise seen along normals
  int surfaceNormalNodes = 0;  ///< nodes whose normal came from the surface, not from triangles
};

/// One tessellation of the whole shape.
struct CadMeshData {
  double deflection = 0.0;          ///< relative, as asked
  double absoluteDeflection = 0.0;  ///< model units
  std::vector<CadFaceMesh> faces;   ///< faces that have a triangulation with UV nodes
  int facesWithoutMesh = 0;         ///< faces BRepMesh left untriangulated (or without UV)
  double meshSeconds = 0.0;         ///< wall time of BRepMesh_IncrementalMesh alone (benchmarks)
};

/// What patchlight asks of OpenCASCADE. Functions return false with a one-line *error naming
/// the path on failure and never throw.
class CadModule {
 public:
  /// Reads `path` (.step/.stp, .iges/.igs, .brep; by extension) into *out.
  virtual bool Read(const std::string& path, const CadReadOptions& options, CadModelData* out,
                    std::string* error) const = 0;
  /// Reads `path` as Read does (same faces, same order) and tessellates it once per
  /// options.deflections entry, in that order, into *out.
  virtual bool Mesh(const std::string& path, const CadMeshOptions& options,
                    std::vector<CadMeshData>* out, std::string* error) const = 0;

 protected:
  ~CadModule() = default;  // owned by the module: never deleted through this interface
};

/// The module, loaded on the first call; the result (module or error) is kept for the rest of
/// the process. Null with *error saying what is missing.
const CadModule* LoadCadModule(std::string* error);

namespace detail {
/// Loads the module from exactly `path`, uncached (tests; LoadCadModule's last step).
const CadModule* LoadCadModuleFrom(const std::string& path, std::string* error);
/// The candidate paths LoadCadModule tries when the environment variable is not set.
std::vector<std::string> CadModuleCandidates();
}  // namespace detail

}  // namespace patchlight
