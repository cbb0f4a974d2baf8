// One door for every model: the extension (or the builtin: prefix) picks the reader.
#include "surfaces/model_loader.h"

#include "surfaces/bpt_reader.h"
#include "surfaces/builtin_models.h"
#include "surfaces/cad_reader.h"
#include "surfaces/composite_patch_set.h"
#include "surfaces/obj_cage_reader.h"
#include "surfaces/obj_freeform_reader.h"
#include "surfaces/subdivision_surface.h"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <sstream>
#include <system_error>

namespace patchlight {
namespace {

std::string Lowercase(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  return s;
}

// OpenSubdiv names its regression shapes after their scheme; a cage called loop_*.obj is
// meant for Loop, bilinear_*.obj for bilinear. Anything else gets Catmull-Clark.
SubdivisionScheme SchemeFromFileName(const std::string& path) {
  std::string stem = Lowercase(std::filesystem::path(path).filename().string());
  if (stem.starts_with("loop_")) return SubdivisionScheme::Loop;
  if (stem.starts_with("bilinear_")) return SubdivisionScheme::Bilinear;
  return SubdivisionScheme::Catmark;
}

// A readable regular file, or a one-line reason why not.
bool CheckReadableFile(const std::string& path, std::string* error) {
  std::error_code ec;
  auto status = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(status)) {
    *error = path + ": no such file";
    return false;
  }
  if (std::filesystem::is_directory(status)) {
    *error = path + ": is a directory, expected a model file (.bpt, .obj, .step, .iges or .brep)";
    return false;
  }
  return true;
}

// An OBJ file: polygon faces become a subdivision cage, free-form surfaces (cstype/surf)
// Bézier patches; a file with both gives both, faces first. A file with no free-form statement
// goes to the cage reader alone, exactly as before free-form support.
LoadedModel LoadObj(const std::string& spec, const ModelLoadOptions& options, std::string* error) {
  LoadedModel model;
  model.source = spec;
  SubdivisionOptions subdiv;
  if (options.scheme.empty()) {
    subdiv.scheme = SchemeFromFileName(spec);
  } else if (auto scheme = ParseSubdivisionScheme(options.scheme)) {
    subdiv.scheme = *scheme;
  } else {
    *error =
        "unknown subdivision scheme '" + options.scheme + "': expected catmark, loop or bilinear";
    return model;
  }
  const std::string subdivKind =
      "subdivision (" + std::string(SubdivisionSchemeName(subdiv.scheme)) + ")";

  std::ifstream in(spec, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  if (!in || in.bad()) {
    *error = spec + ": cannot read file";
    return model;
  }
  if (!ObjHasFreeformStatements(text.str())) {
    std::optional<ObjCage> cage = ReadObjCageText(text.str(), spec, *error);
    if (!cage) return model;
    model.surface = SubdivisionSurface::Create(*cage, subdiv, *error);
    model.kind = subdivKind;
    return model;
  }

  std::optional<ObjFreeformModel> freeform = ReadObjFreeformText(text.str(), spec, *error);
  if (!freeform) return model;
  for (const std::string& warning : freeform->warnings) std::cerr << "warning: " << warning << "\n";
  // Trimmed surfaces render through their trims (render/ asks PatchSet::Trim per patch).
  const std::shared_ptr<const PatchSet> surfaces =
      freeform->trimmed ? std::shared_ptr<const PatchSet>(freeform->trimmed) : freeform->patches;
  std::shared_ptr<const PatchSet> faces;
  if (freeform->numFaces > 0) {
    std::optional<ObjCage> cage = ReadObjCageText(freeform->polygonText, spec, *error);
    if (!cage) return model;
    faces = SubdivisionSurface::Create(*cage, subdiv, *error);
    if (!faces) return model;
  }
  std::string surfKind = "bezier (" + std::to_string(freeform->numSurfaces) +
                         " OBJ free-form surface" + (freeform->numSurfaces == 1 ? "" : "s");
  if (freeform->trimmed) {
    int trimmedSurfaces = 0, last = -1;
    for (size_t p = 0; p < freeform->patchTrims.size(); ++p)
      if (freeform->patchTrims[p].domain && freeform->patchSurface[p] != last) {
        last = freeform->patchSurface[p];
        ++trimmedSurfaces;
      }
    surfKind += ", " + std::to_string(trimmedSurfaces) + " trimmed";
  }
  surfKind += ")";
  if (freeform->patches->NumPatches() == 0) {
    if (!faces) {
      *error = spec + ": no surfaces or faces (expected surf or f statements)";
      return model;
    }
    model.surface = faces;
    model.kind = subdivKind;
  } else if (!faces) {
    model.surface = surfaces;
    model.kind = surfKind;
  } else {
    model.surface = std::make_shared<CompositePatchSet>(
        std::vector<std::shared_ptr<const PatchSet>>{faces, surfaces});
    model.kind = subdivKind + " + " + surfKind;
  }
  return model;
}

}  // namespace

std::vector<std::string> SubdivisionSchemeNames() {
  return {"catmark", "loop", "bilinear"};
}

LoadedModel LoadModel(const std::string& spec, const ModelLoadOptions& options,
                      std::string* error) {
  LoadedModel model;
  model.source = spec;
  if (IsBuiltinName(spec)) {
    model.surface = BuiltinModel(spec, error);
    model.kind = "bezier";
    return model;
  }
  if (!CheckReadableFile(spec, error)) return model;

  std::string ext = Lowercase(std::filesystem::path(spec).extension().string());
  if (ext == ".bpt") {
    model.surface = ReadBptFile(spec, error);
    model.kind = "bezier";
    return model;
  }
  if (ext == ".obj") return LoadObj(spec, options, error);
  if (IsCadFileName(spec)) {
    std::optional<CadModel> cad = ReadCadFile(spec, CadReadOptions{}, error);
    if (!cad) return model;
    // A face left out changes the picture: say so, with the first reason.
    if (!cad->failures.empty()) {
      const CadFailure& f = cad->failures.front();
      std::cerr << "warning: " << spec << ": " << cad->failures.size() << " of " << cad->numFaces
                << " faces not converted (face " << f.face << ", " << f.surfaceType << ": "
                << f.reason << ")\n";
    }
    model.surface = cad->surface;
    model.kind = "trimmed bezier (" + DescribeCadModel(*cad) + ")";
    model.cad = std::make_shared<const CadModel>(std::move(*cad));
    return model;
  }
  *error = spec + ": unknown model format '" + ext +
           "': expected .bpt (Bezier patches), .obj (subdivision cage), .step/.stp, .iges/.igs, "
           ".brep (CAD) or builtin:NAME";
  return model;
}

}  // namespace patchlight
