// patchlight — surfaces: the normal study of OpenCASCADE's own meshes of a CAD file: how far the
// normals a CAD viewer shades with are from the exact normals of the surface.
//
// Principles:
//  - Meshes: CadModule::Mesh (BRepMesh_IncrementalMesh) at each deflection, relative to the
//    model's bounding-box diagonal, angular deflection CadMeshOptions::angularDeflection; the
//    node normals are those OpenCASCADE's viewer computes (surfaces/cad/cad_mesh_impl.cpp).
//  - Exact normals come from the converted patches (surfaces/cad_reader.h) at the same (U,V),
//    through CadFacePatches; errors are AngleDegrees (surfaces/normal_study.h).
//  - Sites: `vertex` — mesh nodes inside a face's triangulation; `boundary` — nodes on its
//    boundary (the face's edges, seams included); `interior-sample` — seeded random points of
//    every triangle (b uniform over the triangle), where the node normals are blended by b (a
//    viewer's Gouraud/Phong interpolation) and compared with the exact normal at the blended
//    (U,V), the point the linear (U,V) interpolation maps the sample to; `interior-closest` — the
//    same samples against the exact normal at the surface point closest to the mesh point
//    (Gauss-Newton on the patch holding the blended (U,V), clamped to it).
//  - Positions: max_dist_rel, relative to the diagonal: at nodes |node − S(U,V)|, at interior
//    samples |Σ b P − S(Σ b (U,V))| and, for interior-closest, the distance to the closest
//    point (the mesh's true deviation, bounded by the deflection).
//  - Rows per face type ("plane", "cylinder", ..., and "all"), per deflection, per site; the
//    order per (type, site) is the least-squares slope of log(rms) (and log(max)) against
//    log(deflection): error ∝ deflection^p.
//  - Never NaN in any output.
#pragma once

#include "surfaces/cad_mesh.h"
#include "surfaces/normal_study.h"

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace patchlight {

/// The deflections `study` uses on a CAD file when none are given (relative to the diagonal).
inline const std::vector<double> kDefaultCadStudyDeflections{1e-2, 3e-3, 1e-3, 3e-4};

/// The sites of a CAD mesh study, in output order.
std::span<const std::string_view> CadStudySites();

struct CadStudyOptions {
  CadMeshOptions mesh{.deflections = kDefaultCadStudyDeflections};
  std::uint64_t seed = 1;
  int samplesPerTriangle = 4;
};

struct CadStudyRow {
  double deflection = 0.0;  ///< relative to the diagonal
  std::string faceType;     ///< a CadFace surface type, or "all"
  std::string site;         ///< one of CadStudySites()
  ErrorStats stats;
  std::int64_t triangles = 0;  ///< mesh triangles on the faces of this type
  double maxDistance = 0.0;    ///< relative to the diagonal (see the principles)
};

struct CadStudyOrder {
  std::string faceType, site;
  int numDeflections = 0;
  std::optional<double> rmsOrder, maxOrder;  ///< p in error ∝ deflection^p
};

struct CadStudyResult {
  std::vector<CadStudyRow> rows;      ///< by deflection, then face type ("all" last), then site
  std::vector<CadStudyOrder> orders;  ///< by face type, then site
  int facesWithoutMesh = 0;           ///< summed over the meshes
  int facesNotConverted = 0;          ///< mesh faces with no converted patches (skipped)
};

/// The rows of one mesh of `model` (its faces matched by CadFace::index).
std::vector<CadStudyRow> StudyCadMesh(const CadModel& model, const CadMeshData& mesh,
                                      int samplesPerTriangle, std::uint64_t seed,
                                      int* facesNotConverted);

/// Meshes `path` (already read into `model`) at every deflection and studies each mesh. False
/// and a one-line *error naming the file on failure.
bool RunCadMeshStudy(const std::string& path, const CadModel& model, const CadStudyOptions& options,
                     CadStudyResult* result, std::string* error);

/// model,deflection,method,face_type,site,count,max_deg,rms_deg,mean_deg,p99_deg,triangles,
/// max_dist_rel (method is "occt"; 17 significant digits).
std::string CadStudyCsv(const CadStudyResult& result, std::string_view model);

/// {"model", "angular_deflection_rad", "seed", "samples_per_triangle", "rows": [the CSV's
/// columns], "orders": [{"face_type", "site", "deflections", "rms_order", "max_order"}]}.
std::string CadStudyJson(const CadStudyResult& result, std::string_view model,
                         const CadStudyOptions& options);

}  // namespace patchlight
