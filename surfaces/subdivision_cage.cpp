// A control cage in OpenSubdiv's terms: the checks SubdivisionSurface::Create makes of a cage,
// and the Far::TopologyRefiner built from it (surfaces/subdivision_cage.h).
#include "surfaces/subdivision_cage.h"

#include <opensubdiv/bfr/limits.h>
#include <opensubdiv/far/topologyDescriptor.h>
#include <opensubdiv/far/topologyRefinerFactory.h>
#include <opensubdiv/sdc/options.h>

#include <string>
#include <vector>

namespace patchlight {
namespace {

namespace Bfr = OpenSubdiv::Bfr;
namespace Far = OpenSubdiv::Far;
namespace Sdc = OpenSubdiv::Sdc;

// Bfr's approximation levels are 4-bit refinement depths like Far's adaptive isolation.
constexpr int kMaxApproxLevel = 10;

Sdc::SchemeType ToSdc(SubdivisionScheme scheme) {
  switch (scheme) {
    case SubdivisionScheme::Loop:
      return Sdc::SCHEME_LOOP;
    case SubdivisionScheme::Bilinear:
      return Sdc::SCHEME_BILINEAR;
    case SubdivisionScheme::Catmark:
      break;
  }
  return Sdc::SCHEME_CATMARK;
}

Sdc::Options ToSdcOptions(const ObjCage& cage) {
  Sdc::Options o;
  switch (cage.boundary) {
    case BoundaryInterpolation::None:
      o.SetVtxBoundaryInterpolation(Sdc::Options::VTX_BOUNDARY_NONE);
      break;
    case BoundaryInterpolation::EdgeOnly:
      o.SetVtxBoundaryInterpolation(Sdc::Options::VTX_BOUNDARY_EDGE_ONLY);
      break;
    case BoundaryInterpolation::EdgeAndCorner:
      o.SetVtxBoundaryInterpolation(Sdc::Options::VTX_BOUNDARY_EDGE_AND_CORNER);
      break;
  }
  o.SetCreasingMethod(cage.creaseMethod == CreaseMethod::Chaikin ? Sdc::Options::CREASE_CHAIKIN
                                                                 : Sdc::Options::CREASE_UNIFORM);
  o.SetTriangleSubdivision(cage.smoothTriangles ? Sdc::Options::TRI_SUB_SMOOTH
                                                : Sdc::Options::TRI_SUB_CATMARK);
  return o;
}

}  // namespace

// Crease and corner weights are float in Far.
std::unique_ptr<Far::TopologyRefiner> detail::CreateRefiner(const ObjCage& cage,
                                                            SubdivisionScheme scheme) {
  std::vector<Far::Index> creasePairs;
  std::vector<float> creaseWeights;
  for (const CageCrease& c : cage.creases) {
    creasePairs.push_back(c.v0);
    creasePairs.push_back(c.v1);
    creaseWeights.push_back(static_cast<float>(c.sharpness));
  }
  std::vector<Far::Index> cornerVertices;
  std::vector<float> cornerWeights;
  for (const CageCorner& c : cage.corners) {
    cornerVertices.push_back(c.vertex);
    cornerWeights.push_back(static_cast<float>(c.sharpness));
  }
  Far::TopologyDescriptor desc;
  desc.numVertices = cage.NumVertices();
  desc.numFaces = cage.NumFaces();
  desc.numVertsPerFace = cage.faceSizes.data();
  desc.vertIndicesPerFace = cage.faceIndices.data();
  desc.numCreases = static_cast<int>(cage.creases.size());
  desc.creaseVertexIndexPairs = creasePairs.data();
  desc.creaseWeights = creaseWeights.data();
  desc.numCorners = static_cast<int>(cage.corners.size());
  desc.cornerVertexIndices = cornerVertices.data();
  desc.cornerWeights = cornerWeights.data();
  desc.numHoles = static_cast<int>(cage.holes.size());
  desc.holeIndices = cage.holes.data();

  using Factory = Far::TopologyRefinerFactory<Far::TopologyDescriptor>;
  return std::unique_ptr<Far::TopologyRefiner>(
      Factory::Create(desc, Factory::Options(ToSdc(scheme), ToSdcOptions(cage))));
}

namespace {

bool CheckApproxLevels(const SubdivisionOptions& options, const std::string& name,
                       std::string& error) {
  if (options.approxLevelSmooth < 1 || options.approxLevelSmooth > kMaxApproxLevel ||
      options.approxLevelSharp < 1 || options.approxLevelSharp > kMaxApproxLevel) {
    error = name + ": approximation levels must be in 1.." + std::to_string(kMaxApproxLevel) +
            ", got smooth " + std::to_string(options.approxLevelSmooth) + " and sharp " +
            std::to_string(options.approxLevelSharp);
    return false;
  }
  return true;
}

// What the reader guarantees, checked again for cages built in code (OpenSubdiv does not
// check indices), and the scheme rules the reader cannot know: Loop takes triangles only;
// Bfr bounds the face size.
bool CheckFaces(const ObjCage& cage, SubdivisionScheme scheme, const std::string& name,
                std::string& error) {
  if (cage.faceSizes.empty()) {
    error = name + ": no faces";
    return false;
  }
  // A cage built in code rather than read need not carry source lines; name faces then.
  const bool haveLines = cage.faceLines.size() == cage.faceSizes.size();
  auto where = [&](int f) {
    return haveLines ? name + ":" + std::to_string(cage.faceLines[f]) + ": "
                     : name + ": face " + std::to_string(f) + ": ";
  };
  std::size_t total = 0;
  for (int n : cage.faceSizes) total += n < 0 ? 0 : static_cast<std::size_t>(n);
  if (total != cage.faceIndices.size()) {
    error = name + ": face sizes add up to " + std::to_string(total) + " but there are " +
            std::to_string(cage.faceIndices.size()) + " face indices";
    return false;
  }
  for (int f = 0, offset = 0; f < cage.NumFaces(); offset += cage.faceSizes[f++]) {
    const int n = cage.faceSizes[f];
    if (n < 3) {
      error = where(f) + "a face needs at least 3 vertices, got " + std::to_string(n);
      return false;
    }
    for (int k = 0; k < n; ++k) {
      const int v = cage.faceIndices[offset + k];
      if (v < 0 || v >= cage.NumVertices()) {
        error = where(f) + "vertex index " + std::to_string(v) + " out of range (0-based, " +
                std::to_string(cage.NumVertices()) + " vertices)";
        return false;
      }
    }
    if (scheme == SubdivisionScheme::Loop && n != 3) {
      error = where(f) + "face has " + std::to_string(n) +
              " vertices; the loop scheme takes triangles only";
      return false;
    }
    if (n > Bfr::Limits::MaxFaceSize()) {
      error = where(f) + "face has " + std::to_string(n) + " vertices; at most " +
              std::to_string(Bfr::Limits::MaxFaceSize()) + " are supported";
      return false;
    }
  }
  return true;
}

// Crease, corner and hole tags name existing vertices and faces.
bool CheckTags(const ObjCage& cage, const std::string& name, std::string& error) {
  auto fail = [&](const std::string& what) {
    error = name + ": " + what;
    return false;
  };
  for (const CageCrease& c : cage.creases)
    if (c.v0 < 0 || c.v0 >= cage.NumVertices() || c.v1 < 0 || c.v1 >= cage.NumVertices())
      return fail("crease vertex out of range");
  for (const CageCorner& c : cage.corners)
    if (c.vertex < 0 || c.vertex >= cage.NumVertices()) return fail("corner vertex out of range");
  for (int h : cage.holes)
    if (h < 0 || h >= cage.NumFaces()) return fail("hole face out of range");
  return true;
}

}  // namespace

bool detail::CheckCage(const ObjCage& cage, const SubdivisionOptions& options,
                       const std::string& name, std::string& error) {
  return CheckApproxLevels(options, name, error) && CheckFaces(cage, options.scheme, name, error) &&
         CheckTags(cage, name, error);
}

std::optional<SubdivisionScheme> ParseSubdivisionScheme(std::string_view name) {
  if (name == "catmark") return SubdivisionScheme::Catmark;
  if (name == "loop") return SubdivisionScheme::Loop;
  if (name == "bilinear") return SubdivisionScheme::Bilinear;
  return std::nullopt;
}

std::string_view SubdivisionSchemeName(SubdivisionScheme scheme) {
  switch (scheme) {
    case SubdivisionScheme::Loop:
      return "loop";
    case SubdivisionScheme::Bilinear:
      return "bilinear";
    case SubdivisionScheme::Catmark:
      break;
  }
  return "catmark";
}

}  // namespace patchlight
