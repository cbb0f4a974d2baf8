// patchlight render's flags: what the command line gives (RenderArgs), the flags that fill
// it, and the layer of RenderSettings it makes (render/scene/render_settings.h: the layer over
// the scene file's, which lies over the defaults).
#pragma once

#include "samples/cli_model.h"

#include "render/scene/render_settings.h"

#include <CLI/CLI.hpp>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace patchlight {

/// The render command's arguments as given; empty strings and unset optionals: not given.
struct RenderArgs {
  ModelArgs model;
  std::string output;
  std::string size;
  std::optional<int> spp;
  std::string eye, target, up;
  std::optional<double> fov;
  std::optional<double> orthoHeight;
  std::string mode;
  std::vector<std::string> lights;
  std::string ambient;
  std::string material;
  bool flipNormals = false;
  std::string filter;
  std::optional<float> filterWidth;
  std::optional<double> shadingRate;
  std::string shade;
  bool exactHits = false;
  std::optional<uint32_t> seed;
  std::optional<int> threads;
  std::string normals;
  double deflection = 1e-3;  // --normals occt: OpenCASCADE's linear deflection, of the size
  std::optional<int> level;
  std::optional<double> maxError;
  bool logScale = false;
  bool quiet = false;
  std::string aovs;
  std::optional<int> bits;
  std::string frames;  // --frames A-B[:STEP]; empty: frame 0 to the output as named
  bool skipExisting = false;
  std::string region;  // --region X0,Y0,X1,Y1; empty: the whole frame
  // Interleaved by default: no message while rendering and no dispatcher on rank 0, and with
  // many tiles per rank (2040 at 1080p) the scattered tiles balance (docs/cluster.md).
  std::string mpiTiles = "interleaved";
};

/// Registers render's flags (all but the model, which AddModelOptions adds) on `cmd`, writing
/// into *args, which must outlive the parse.
void AddRenderFlags(CLI::App* cmd, RenderArgs* args);

/// The command line's layer of settings: each flag given sets its field, the others stay unset.
/// std::nullopt and *error (one line naming the flag) for a value that does not parse.
std::optional<RenderSettings> CommandLineLayer(const RenderArgs& args, std::string* error);

}  // namespace patchlight
