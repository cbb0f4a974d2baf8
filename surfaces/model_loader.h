// patchlight — one door for every model a user can name: a file or a built-in.
#pragma once

#include "surfaces/surface.h"

#include <memory>
#include <string>
#include <vector>

namespace patchlight {

struct CadModel;  // surfaces/cad_reader.h

/// How to turn a file into a PatchSet.
struct ModelLoadOptions {
  /// Subdivision scheme for OBJ cages: "catmark", "loop" or "bilinear". Empty: from the file
  /// name's prefix (OpenSubdiv's shapes are named loop_*, bilinear_*, catmark_*), else catmark.
  std::string scheme;
};

/// A loaded model and what the program should say about it.
struct LoadedModel {
  std::shared_ptr<const PatchSet> surface;
  std::string kind;    ///< "bezier", "subdivision (catmark)", ...
  std::string source;  ///< the file path or "builtin:NAME"
  /// CAD files only: what the CAD reader read (parts, colours, faces, loops, units), whose
  /// `surface` is this model's.
  std::shared_ptr<const CadModel> cad;
};

/// Loads `spec`: "builtin:NAME", or a path whose extension picks the reader (.bpt, .obj;
/// .step/.stp, .iges/.igs and .brep through the CAD reader, surfaces/cad_reader.h).
/// On failure returns a LoadedModel with a null surface and sets *error to one line naming the
/// file, the line and what was expected.
LoadedModel LoadModel(const std::string& spec, const ModelLoadOptions& options, std::string* error);

/// The subdivision schemes LoadModel accepts, for --help and validation.
std::vector<std::string> SubdivisionSchemeNames();

}  // namespace patchlight
