// patchlight info MODEL: what a model holds, and what its geometry looks like.
#include "samples/cli.h"
#include "samples/cli_model.h"

#include "surfaces/bezier_patch.h"
#include "surfaces/cad_info.h"
#include "surfaces/model_info.h"
#include "surfaces/subdivision_surface.h"

#include <iostream>
#include <memory>

namespace patchlight {
namespace {

void PrintSubdivisionInfo(const SubdivisionSurface& s, std::ostream& out) {
  const SubdivisionInfo& info = s.Info();
  out << "scheme " << SubdivisionSchemeName(s.Options().scheme) << " (approximation levels "
      << s.Options().approxLevelSmooth << " smooth, " << s.Options().approxLevelSharp << " sharp)\n"
      << info.faces << " faces (" << info.irregularFaces << " irregular)\n"
      << info.extraordinaryVertices << " extraordinary vertices, " << info.boundaryEdges
      << " boundary edges\n"
      << info.creases << " crease edges, " << info.corners << " corners, " << info.holes
      << " holes\n";
  const int bfrFaces = info.faces - info.holes - info.bezierFaces - info.pieceFaces;
  out << "evaluation: " << info.bezierFaces << " regular faces as Bezier patches, "
      << info.pieceFaces << " faces as " << info.bezierPieces << " Bezier, " << info.bsplinePieces
      << " B-spline and " << info.gregoryPieces << " Gregory pieces, " << bfrFaces
      << " faces through Bfr\n";
}

int RunInfo(const ModelArgs& args) {
  std::string error;
  LoadedModel model = LoadModelFromArgs(args, &error);
  if (!model.surface) return Fail(error);

  std::cout << model.source << ": " << model.kind << "\n";
  if (model.cad) std::cout << FormatCadInfo(*model.cad);
  if (auto bezier = std::dynamic_pointer_cast<const BezierPatchSet>(model.surface))
    std::cout << bezier->DegreeSummary() << ", "
              << (bezier->AnyRational() ? "rational" : "polynomial") << "\n";
  if (auto subdiv = std::dynamic_pointer_cast<const SubdivisionSurface>(model.surface))
    PrintSubdivisionInfo(*subdiv, std::cout);
  std::cout << FormatModelInfo(AnalyzeModel(*model.surface)) << "\n";
  return 0;
}

}  // namespace

CommandRunner AddInfoCommand(CLI::App& app) {
  auto args = std::make_shared<ModelArgs>();
  CLI::App* cmd = app.add_subcommand(
      "info",
      "Describe a model: patches and degrees (or faces, creases and extraordinary vertices of a "
      "cage), bounds, degenerate edges and corners with their normals, whether the model "
      "looks outward- or inward-oriented, and for trimmed surfaces their faces, loops, curves "
      "and the fraction of each face's domain the trims keep; for CAD files also their parts "
      "(names, "
      "faces, colours, instances), faces by surface type, loops, approximated faces, units and "
      "bounds.");
  AddModelOptions(cmd, args.get(), /*modelRequired=*/true);
  return [args] { return RunInfo(*args); };
}

}  // namespace patchlight
