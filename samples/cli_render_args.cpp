// patchlight render's flags and the layer of settings they make (samples/cli_render_args.h).
#include "samples/cli_render_args.h"

#include "samples/cli_cad_mesh.h"
#include "samples/cli_shorthands.h"

#include "render/aov.h"
#include "render/limits.h"
#include "shading/materials.h"
#include "surfaces/bpt_reader.h"
#include "surfaces/builtin_models.h"

namespace patchlight {
namespace {

// The flags of RenderOptions' fields.
bool ParseOptionFlags(const RenderArgs& args, RenderSettings* s, std::string* error) {
  if (!args.size.empty() && !ParseSize(args.size, &s->width.emplace(), &s->height.emplace(), error))
    return false;
  s->samplesPerPixel = args.spp;
  if (!args.filter.empty()) s->filter = args.filter;
  s->filterWidth = args.filterWidth;
  s->shadingRate = args.shadingRate;
  if (!args.shade.empty())  // the names are checked by CLI11, as are those of --normals, --mode
    s->shade = args.shade == "per-sample" ? ShadeFrequency::PerSample : ShadeFrequency::PerPixel;
  if (args.exactHits) s->exactHits = true;
  s->seed = args.seed;
  s->threads = args.threads;
  if (!args.normals.empty() && args.normals != kOcctNormals)
    s->meshNormals = ParseNormalMethod(args.normals);
  s->meshLevel = args.level;
  s->maxErrorDegrees = args.maxError;
  if (args.logScale) s->errorLogScale = true;
  if (!args.mode.empty()) s->mode = ParseRenderMode(args.mode);
  if (!args.aovs.empty() && !ParseAovList(args.aovs, &s->aovs.emplace(), error)) return false;
  if (!args.output.empty()) s->output = args.output;
  return true;
}

// The flags of the scene's look: ambient, material, orientation and lights.
bool ParseLookFlags(const RenderArgs& args, RenderSettings* s, std::string* error) {
  auto fail = [&](const std::string& message) {
    *error = message;
    return false;
  };
  if (!args.ambient.empty()) {
    if (!ParseVec3(args.ambient, &s->ambient.emplace(), error)) return fail("--ambient: " + *error);
    if (s->ambient->r < 0.0f || s->ambient->g < 0.0f || s->ambient->b < 0.0f)
      return fail("--ambient: \"" + args.ambient + "\": expected 3 numbers >= 0 (linear RGB)");
  }
  if (!args.material.empty() && !ParseMaterial(args.material, &s->material.emplace(), error))
    return fail("--material: " + *error);
  if (args.flipNormals) s->flipNormals = true;
  if (!args.lights.empty()) {
    std::vector<Light>& lights = s->lights.emplace();
    for (const std::string& text : args.lights)
      if (!ParseLight(text, &lights.emplace_back(), error)) return fail("--light: " + *error);
  }
  return true;
}

// The camera's flags; --ortho is the projection and its height at once.
bool ParseCameraFlags(const RenderArgs& args, CameraSettings* c, std::string* error) {
  auto fail = [&](const std::string& message) {
    *error = message;
    return false;
  };
  if (!args.eye.empty() && !ParseVec3(args.eye, &c->eye.emplace(), error))
    return fail("--eye: " + *error);
  if (!args.target.empty() && !ParseVec3(args.target, &c->target.emplace(), error))
    return fail("--target: " + *error);
  if (!args.up.empty() && !ParseVec3(args.up, &c->up.emplace(), error))
    return fail("--up: " + *error);
  c->fovDegrees = args.fov;
  if (args.orthoHeight) {
    c->projection = Projection::Orthographic;
    c->orthoHeight = args.orthoHeight;
  }
  return true;
}

}  // namespace

std::optional<RenderSettings> CommandLineLayer(const RenderArgs& args, std::string* error) {
  RenderSettings s;
  if (!ParseOptionFlags(args, &s, error) || !ParseLookFlags(args, &s, error) ||
      !ParseCameraFlags(args, &s.camera, error))
    return std::nullopt;
  return s;
}

void AddRenderFlags(CLI::App* cmd, RenderArgs* args) {
  cmd->add_option("-o,--output", args->output,
                  "Output image; the extension picks the format (default: the model's name "
                  "with .png, e.g. teapot.png)");
  cmd->add_option("--size", args->size,
                  "Image size WIDTHxHEIGHT, each side 1.." + std::to_string(kMaxImageSide) +
                      " (default 1920x1080)");
  cmd->add_option("--spp", args->spp,
                  "Samples per pixel, stratified and jittered (rounded to a square; default 16)")
      ->check(CLI::Range(1, kMaxSamplesPerPixel));
  cmd->add_option("--eye", args->eye, "Camera position X,Y,Z (default: framed from the bounds)");
  cmd->add_option("--target", args->target, "Point looked at X,Y,Z (default: bounds centre)");
  cmd->add_option("--up", args->up, "Up vector X,Y,Z (default 0,0,1)");
  cmd->add_option("--fov", args->fov, "Vertical field of view, degrees (default 30 when framed)")
      ->check(CLI::Range(0.01, 179.0));
  cmd->add_option("--ortho", args->orthoHeight,
                  "Orthographic projection with this view height in world units")
      ->check(CLI::PositiveNumber);
  cmd->add_option(
         "--mode", args->mode,
         "What to show (default phong: Phong lighting with the exact normal at every visible "
         "sample; --shade per-pixel lights once per pixel and visible patch)")
      ->check(CLI::IsMember(
          std::vector<std::string>(RenderModeNames().begin(), RenderModeNames().end())));
  cmd->add_option("--light", args->lights,
                  "A light (repeatable; replaces the default pair): point:X,Y,Z[:R,G,B], "
                  "dir:DX,DY,DZ[:R,G,B] or spot:X,Y,Z:DX,DY,DZ[:R,G,B[:cone[:delta[:exp]]]]");
  cmd->add_option("--ambient", args->ambient, "Ambient light R,G,B (default 1,1,1)");
  cmd->add_option("--material", args->material,
                  "Material: a preset (" + JoinNames(MaterialPresetNames()) +
                      ") or ka,kd,ks,n (default plastic; a CAD file's own colours colour it "
                      "only when no material is given)");
  cmd->add_flag("--flip-normals", args->flipNormals,
                "Reverse the model's orientation (N -> -N), e.g. for Newell's teacup");
  cmd->add_option(
         "--filter", args->filter,
         "Reconstruction filter, one of OpenImageIO 2.4's Filter2D family (default gaussian)")
      ->check(CLI::IsMember(std::vector<std::string>(FilterNames().begin(), FilterNames().end())));
  cmd->add_option("--filter-width", args->filterWidth,
                  "Filter width in pixels (default: the filter's recommended width)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--shading-rate", args->shadingRate,
                  "Longest micropolygon edge in pixels (default 4); edges are split further "
                  "until they stay within 0.08 of the sample spacing of the surface's outline "
                  "(0.02 px at 16 spp, 0.04 px at 4). Micropolygons decide visibility only: "
                  "shading is at the exact (u,v) either way")
      ->check(CLI::Range(0.05, 64.0));
  cmd->add_option("--shade", args->shade,
                  "How often to light the exact-normal modes (phong, normals): per-sample, every "
                  "visible sample at its own (u,v) (the default; the mesh modes always do), or "
                  "per-pixel, once per pixel and visible patch at the mean (u,v) of its samples")
      ->check(CLI::IsMember({"per-pixel", "per-sample"}));
  cmd->add_flag("--exact-hits", args->exactHits,
                "phong, normals: move each shading point by Newton steps onto the surface point "
                "that projects exactly onto its samples' position, instead of the micropolygon's "
                "interpolated (u,v) (two Newton steps per shading point: about 2.3x the CPU "
                "time for the default teapot, +15% with --shade per-pixel)");
  cmd->add_option("--seed", args->seed, "Seed of the sample jitter (default 0)");
  cmd->add_option("--threads", args->threads, "Threads (default 0: all cores)")
      ->check(CLI::Range(0, 1024));
  // The mesh modes (facet, gouraud, phong-mesh, error) and the error heat map.
  std::vector<std::string> methods;
  for (NormalMethod m : AllNormalMethods()) methods.emplace_back(NormalMethodName(m));
  const std::string methodNames =
      JoinNames(std::vector<std::string_view>(methods.begin(), methods.end()));
  methods.emplace_back(kOcctNormals);
  cmd->add_option("--normals", args->normals,
                  "Mesh-derived normals of the mesh modes (facet, gouraud, phong-mesh, error): " +
                      methodNames +
                      " (default area); or occt, CAD files only (not gouraud): OpenCASCADE's own "
                      "mesh at --deflection with the normals its viewer shades with")
      ->check(CLI::IsMember(methods));
  cmd->add_option("--deflection", args->deflection,
                  "--normals occt: OpenCASCADE's linear deflection, a fraction of the model's "
                  "bounding-box diagonal (angular deflection 0.5 rad)")
      ->capture_default_str();
  cmd->add_option("--level", args->level,
                  "Cells per patch edge of the mesh modes' normal mesh (default 8)")
      ->check(CLI::Range(1, kMaxRenderMeshLevel));
  cmd->add_option("--max-error", args->maxError,
                  "Error mode: top of the colour scale in degrees (default: the largest visible)")
      ->check(CLI::Range(0.0, 180.0));
  cmd->add_flag("--log-scale", args->logScale,
                "Error mode: logarithmic colour scale over 3 decades below the maximum");
  cmd->add_option(
      "--aov", args->aovs,
      "Data channels next to RGBA, comma-separated, .exr only: " + JoinNames(AovNames()) +
          " (one representative sample per pixel; see docs/outputs.md)");
  cmd->add_option("--bits", args->bits,
                  "Bits per channel of .png and .tif: 8 or 16 (default 8; .exr is float)")
      ->check(CLI::IsMember(std::vector<int>{8, 16}));
  cmd->add_option("--frames", args->frames,
                  "Frames A-B[:STEP] (or one frame A) of the scene's camera animation, each to "
                  "the output with its runs of '#' replaced by the zero-padded frame number "
                  "(e.g. -o turn.####.png); the jitter seed mixes in the frame, frame 0 keeps it");
  cmd->add_flag("--skip-existing", args->skipExisting,
                "Skip frames whose output file exists (outputs are written atomically, so an "
                "existing one is complete)");
  cmd->add_option("--region", args->region,
                  "Render only the pixels x in [X0,X1), y in [Y0,Y1) of the frame: X0,Y0,X1,Y1 "
                  "(pbrt-v4's pixel bounds). The pixels equal the whole render's bit for bit; "
                  "EXR and TIFF store the region inside the frame's display window, PNG the "
                  "cropped pixels with the offset (oFFs) and frame size (text); assemble with "
                  "'patchlight merge' or, for EXR, oiiotool --paste (docs/outputs.md). Depth "
                  "mode, and error mode without --max-error, still compute every tile for the "
                  "frame's value range");
  cmd->add_option("--mpi-tiles", args->mpiTiles,
                  "Under mpirun: how the ranks share a frame's tiles: interleaved (tile k to rank "
                  "k mod N, no messages while rendering) or dynamic (rank 0 hands out the next "
                  "tile to whichever rank asks); default interleaved. Rank 0 writes the image, "
                  "the same bytes as one process. With at least as many --frames as ranks, the "
                  "ranks share whole frames instead (docs/cluster.md)")
      ->check(CLI::IsMember({"interleaved", "dynamic"}));
  cmd->add_flag("-q,--quiet", args->quiet, "Print nothing on success");
  cmd->footer(
      "Limits: image sides <= " + std::to_string(kMaxImageSide) +
      " pixels, <= " + std::to_string(kMaxSamplesPerPixel) +
      " samples per pixel (also in scene files), <= " + std::to_string(kMaxBptPatches) +
      " patches in a .bpt file, Bezier degree <= " + std::to_string(kMaxBezierDegree) +
      ". Exit status 1 for bad input, 2 for usage errors; the image is written to a temporary "
      "file and renamed into place, so a failed render never leaves or replaces a file.");
}

}  // namespace patchlight
