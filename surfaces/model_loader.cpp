// One door for every model: the extension (or the builtin: prefix) picks the reader.
#include "surfaces/model_loader.h"

#include "surfaces/bpt_reader.h"
#include "surfaces/builtin_models.h"
#include "surfaces/obj_cage_reader.h"
#include "surfaces/subdivision_surface.h"

#include <algorithm>
#include <cctype>
#include <filesystem>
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
    *error = path + ": is a directory, expected a model file (.bpt or .obj)";
    return false;
  }
  return true;
}

}  // namespace

std::vector<std::string> SubdivisionSchemeNames() { return {"catmark", "loop", "bilinear"}; }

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
  if (ext == ".obj") {
    SubdivisionOptions subdiv;
    if (options.scheme.empty()) {
      subdiv.scheme = SchemeFromFileName(spec);
    } else if (auto scheme = ParseSubdivisionScheme(options.scheme)) {
      subdiv.scheme = *scheme;
    } else {
      *error = "unknown subdivision scheme '" + options.scheme +
               "': expected catmark, loop or bilinear";
      return model;
    }
    std::optional<ObjCage> cage = ReadObjCageFile(spec, *error);
    if (!cage) return model;
    model.surface = SubdivisionSurface::Create(*cage, subdiv, *error);
    model.kind = "subdivision (" + std::string(SubdivisionSchemeName(subdiv.scheme)) + ")";
    return model;
  }
  *error = spec + ": unknown model format '" + ext +
           "': expected .bpt (Bezier patches), .obj (subdivision cage) or builtin:NAME";
  return model;
}

}  // namespace patchlight
