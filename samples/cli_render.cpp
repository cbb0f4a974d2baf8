// patchlight render [MODEL | SCENE.json] [options]: an image of a model or a scene.
//
// Precedence: built-in defaults < the scene file < the command line, as layers of
// RenderSettings (render/scene/render_settings.h): the scene reader gives the file's, this file
// builds the command line's, and Resolve applies the rules. Without a camera the model's bounds
// are framed from a three-quarter view above; without lights a key and a fill light are placed
// relative to that camera.
#include "samples/cli.h"
#include "samples/cli_cad_colors.h"
#include "samples/cli_cad_mesh.h"
#include "samples/cli_frames.h"
#include "samples/cli_model.h"
#include "samples/cli_shorthands.h"
#include "samples/progress_bar.h"

#include "render/aov.h"
#include "render/camera.h"
#include "render/io/image_io.h"
#include "render/io/oiio_module.h"
#include "render/limits.h"
#include "render/post/error_map.h"
#include "render/renderer.h"
#include "render/scene/camera_path.h"
#include "render/scene/render_settings.h"
#include "render/scene/scene_file.h"
#include "shading/materials.h"
#include "surfaces/bpt_reader.h"
#include "surfaces/builtin_models.h"

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <optional>
#include <span>
#include <system_error>

namespace patchlight {
namespace {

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
};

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

// The command line's layer of settings: each flag given sets its field, the others stay unset.
std::optional<RenderSettings> CommandLineLayer(const RenderArgs& args, std::string* error) {
  RenderSettings s;
  if (!ParseOptionFlags(args, &s, error) || !ParseLookFlags(args, &s, error) ||
      !ParseCameraFlags(args, &s.camera, error))
    return std::nullopt;
  return s;
}

// What to render: a scene file, or one model with the program's defaults.
std::optional<SceneFile> ReadInput(const std::string& input, std::string* error) {
  if (std::filesystem::path(input).extension() == ".json") return ReadSceneFile(input, error);
  SceneFile file;
  ObjectDesc only;
  only.model = input;
  file.objects.push_back(only);
  return file;
}

// Loads every object's model (--scheme, if given, over each object's own); `inputs` gains the
// files read, which the image must not overwrite.
bool LoadSurfaces(const SceneFile& file, const std::string& scheme,
                  std::vector<LoadedModel>* models, std::vector<std::string>* inputs,
                  std::string* error) {
  for (const ObjectDesc& desc : file.objects) {
    const ModelArgs modelArgs{.model = desc.model, .scheme = scheme.empty() ? desc.scheme : scheme};
    LoadedModel model = LoadModelFromArgs(modelArgs, error);
    if (!model.surface) return false;
    if (!IsBuiltinName(desc.model)) inputs->push_back(desc.model);
    models->push_back(std::move(model));
  }
  return true;
}

// The look-at frame must exist, whoever placed the camera (the scene file checks only when it
// writes both eye and target): eye ≠ target, up non-zero and not along the view.
bool CheckLookAt(const CameraDesc& camera, const std::string& upText, std::string* error) {
  const glm::dvec3 view = camera.target - camera.eye;
  if (view == glm::dvec3(0.0)) {
    *error = "--eye, --target: the camera's eye and target coincide";
    return false;
  }
  const double upLength = glm::length(camera.up);
  if (!(upLength > 0.0) ||
      glm::length(glm::cross(glm::normalize(view), camera.up / upLength)) < 1e-9) {
    *error = "--up: expected a non-zero vector not parallel to the view direction, got " +
             (upText.empty() ? std::string("the default") : "\"" + upText + "\"");
    return false;
  }
  return true;
}

bool SamePath(const std::string& a, const std::string& b) {
  std::error_code ec;
  return std::filesystem::exists(b, ec) && std::filesystem::equivalent(a, b, ec);
}

// The default output: the model's or scene's name with .png (builtin:teapot → teapot.png).
std::string DefaultOutput(const std::string& model) {
  std::string name = model.starts_with("builtin:") ? model.substr(8)
                                                   : std::filesystem::path(model).stem().string();
  return (name.empty() ? std::string("render") : name) + ".png";
}

// What the output format can hold, checked before the render: AOVs and float data need EXR;
// --bits chooses 8 or 16 bits for PNG and TIFF, and EXR is always 32-bit float. The format is
// known and, for EXR and TIFF, OpenImageIO's module loads: refused now rather than after the
// render. The error mode's colour bar needs the module for its text too.
bool CheckOutputFormat(const std::string& output, const RenderOptions& options,
                       std::optional<int> bits, ImageWriteOptions* writeOptions,
                       std::string* error) {
  const bool floatOutput = IsFloatImagePath(output);
  if (!options.aovs.empty() && !floatOutput) {
    *error =
        "--aov: " + output + ": AOV channels need an .exr output (PNG and TIFF hold only RGBA)";
    return false;
  }
  writeOptions->threads = options.threads;
  if (bits) {
    if (floatOutput) {
      *error = "--bits: " + output +
               ": EXR is always written as 32-bit float; --bits applies to .png and .tif";
      return false;
    }
    writeOptions->bits = *bits;
  }
  if (!CanWriteImageFormat(output, error)) return false;
  if (options.mode == RenderMode::Error && options.errorColorBar && !LoadOiioModule(error)) {
    *error = output + ": the error mode's colour bar needs " + *error;
    return false;
  }
  return true;
}

// The settings go into the file, with the camera the render used.
ImageMetadata Metadata(const ResolvedRender& render, const CameraDesc& usedCamera,
                       const SceneFile& file, const std::string& input) {
  const RenderOptions& options = render.options;
  std::vector<std::string> modelNames;
  for (const ObjectDesc& desc : file.objects) modelNames.push_back(desc.model);
  ImageMetadata metadata{.description = DescribeRender(options),
                         .attributes = RenderAttributes(options, usedCamera, modelNames)};
  if (std::filesystem::path(input).extension() == ".json")
    metadata.attributes.push_back(
        {"patchlight:scene", std::filesystem::path(input).filename().string()});
  return metadata;
}

// Renders, with a progress bar on stderr for renders over a second when it is a terminal and
// not --quiet.
RenderResult RenderImage(const ResolvedRender& render, bool quiet, std::string* error) {
  RenderOptions options = render.options;
  ProgressBar progress("rendering", !quiet && ProgressBar::StderrIsTerminal());
  options.progress = [&progress](int done, int total) { progress.Update(done, total); };
  RenderResult result = Render(render.scene, options, error);
  progress.Finish();
  return result;
}

void PrintSummary(const std::string& output, const RenderOptions& options, const RenderStats& stats,
                  double writeSeconds) {
  std::fprintf(stderr,
               "patchlight: wrote %s (%dx%d, %d spp, %d patches, %lld micropolygons) in "
               "%.2f s, file written in %.2f s\n",
               output.c_str(), options.width, options.height, stats.samplesPerPixel, stats.patches,
               static_cast<long long>(stats.micropolygons), stats.totalSeconds, writeSeconds);
  if (options.mode == RenderMode::Error)
    std::fprintf(stderr, "patchlight: largest visible normal error %.4g deg (%s)\n",
                 stats.maxErrorDegrees, ErrorCaption(options)[1].c_str());
}

// What every frame of one run shares.
struct FrameInputs {
  const RenderArgs& args;
  const SceneFile& file;
  const RenderSettings& commandLine;
  std::span<const std::shared_ptr<const PatchSet>> surfaces;
  const std::vector<std::string>& inputs;  // files the image must not overwrite
  const SceneFile& scene;  // `file` split by CAD colour, one object per surface: what is resolved
  const std::vector<std::shared_ptr<const MeshNormalSource>>& externalMeshes;  // --normals occt
};

// One frame, resolved and checked: what it renders and how it is written.
struct PreparedFrame {
  FrameJob job;
  std::optional<ResolvedRender> render;
  ImageWriteOptions writeOptions;
};

// Resolves frame `job.frame` (ResolveFrame) and checks its camera and its output: never over
// one of the inputs, and in a format that holds the image.
bool PrepareFrame(const FrameInputs& in, const FrameJob& job, PreparedFrame* frame,
                  std::string* error) {
  frame->job = job;
  frame->render =
      ResolveFrame(in.scene, in.args.model.model, in.commandLine, in.surfaces, job.frame, error);
  if (!frame->render || !CheckLookAt(frame->render->scene.camera, in.args.up, error)) return false;
  frame->render->options.externalMeshes = in.externalMeshes;
  for (const std::string& input : in.inputs)
    if (SamePath(job.output, input)) {
      *error = job.output + ": refusing to write the image over an input file";
      return false;
    }
  frame->writeOptions = ImageWriteOptions{};
  return CheckOutputFormat(job.output, frame->render->options, in.args.bits, &frame->writeOptions,
                           error);
}

// Renders a prepared frame, then writes the image with its settings (and, with --frames, its
// frame number); returns the exit status.
int RenderFrame(const FrameInputs& in, const PreparedFrame& frame) {
  std::string error;
  const ResolvedRender& render = *frame.render;
  const std::string& output = frame.job.output;
  RenderResult result = RenderImage(render, in.args.quiet, &error);
  if (!result) return Fail(error);
  // The error mode's pixels are angles: the heat map and its colour bar are drawn after.
  if (render.options.mode == RenderMode::Error &&
      !ColourErrorRender(render.options, &result, &error))
    return Fail(output + ": " + error);
  ImageMetadata metadata = Metadata(render, result.camera, in.file, in.args.model.model);
  if (!in.args.frames.empty()) metadata.attributes.push_back({"patchlight:frame", frame.job.frame});
  const auto writeStart = std::chrono::steady_clock::now();
  if (!WriteImage(output, result.image, metadata, frame.writeOptions, &error)) return Fail(error);
  const double writeSeconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - writeStart).count();
  if (!in.args.quiet) PrintSummary(output, render.options, result.stats, writeSeconds);
  return 0;
}

int RunRender(const RenderArgs& args) {
  std::string error;
  const std::string& input = args.model.model;

  // 1. The settings: the scene file's layer (or none, for one model), the command line's over it.
  std::optional<RenderSettings> commandLine = CommandLineLayer(args, &error);
  if (!commandLine) return Fail(error);
  std::vector<int> frames;  // --frames' list (without it: frame 0, step 3)
  if (!args.frames.empty() && (frames = ParseFrameRange(args.frames, &error)).empty())
    return Fail(error);
  std::optional<SceneFile> file = ReadInput(input, &error);
  if (!file) return Fail(error);
  RenderSettings settings = file->settings;
  settings.Overlay(*commandLine);

  // 2. The models, once for every frame; CAD files with coloured faces become one object per
  // colour (samples/cli_cad_colors.h).
  std::vector<LoadedModel> models;
  std::vector<std::string> inputs{input};
  if (!LoadSurfaces(*file, args.model.scheme, &models, &inputs, &error)) return Fail(error);
  // --normals occt: OpenCASCADE's mesh of each CAD object, built once for every frame. Its
  // normals are looked up by the faces of the whole file, so objects are not split by colour.
  const bool occt = args.normals == kOcctNormals;
  CadColoredScene colored{.file = *file, .surfaces = {}};
  if (occt)
    for (const LoadedModel& model : models) colored.surfaces.push_back(model.surface);
  else
    colored = ApplyCadColors(settings, *file, models);
  std::vector<std::shared_ptr<const MeshNormalSource>> occtMeshes;
  if (occt && !OcctMeshes(colored.file, colored.surfaces, args.deflection, &occtMeshes, &error))
    return Fail(error);

  // 3. Each frame's output ('#' runs are the frame number only with --frames). A driver that
  // shares the frames among processes splits `jobs`: each job is PrepareFrame'd and rendered
  // on its own.
  const FrameInputs frameInputs{args,   *file,        *commandLine, colored.surfaces,
                                inputs, colored.file, occtMeshes};
  const std::string output = settings.output.value_or(DefaultOutput(input));
  std::vector<FrameJob> jobs{{0, output}};
  if (!args.frames.empty() && !FrameJobs(frames, output, &jobs, &error)) return Fail(error);
  const size_t requested = jobs.size();
  if (args.skipExisting) jobs = MissingFrames(jobs, args.quiet);

  // 4. Every frame is checked before the first is rendered, then each is rendered and written.
  const auto start = std::chrono::steady_clock::now();
  PreparedFrame prepared;
  for (const FrameJob& job : jobs)
    if (!PrepareFrame(frameInputs, job, &prepared, &error)) return Fail(error);
  for (const FrameJob& job : jobs) {
    if (!PrepareFrame(frameInputs, job, &prepared, &error)) return Fail(error);
    if (const int status = RenderFrame(frameInputs, prepared); status != 0) return status;
  }
  if (!args.quiet && requested > 1)
    PrintFramesSummary(
        int(jobs.size()), int(requested - jobs.size()),
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  return 0;
}

}  // namespace

CommandRunner AddRenderCommand(CLI::App& app) {
  auto args = std::make_shared<RenderArgs>();
  CLI::App* cmd = app.add_subcommand(
      "render",
      "Render a model or a JSON scene to an image (.png or .tif 8- or 16-bit sRGB, .exr linear "
      "float with optional AOVs; alpha is coverage). Every visible sample is lit with the exact "
      "normal.");
  AddModelOptions(cmd, &args->model, /*modelRequired=*/false);
  cmd->get_option("model")->description(cmd->get_option("model")->get_description() +
                                        "; or a .json scene file");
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
  cmd->add_option("--mode", args->mode,
                  "What to show (default phong: per-sample lighting with the exact normal)")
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
                  "until they stay within 0.02 px of the surface's outline. Micropolygons decide "
                  "visibility only: shading is at the exact (u,v) either way")
      ->check(CLI::Range(0.05, 64.0));
  cmd->add_option("--shade", args->shade,
                  "How often to light the exact-normal modes (phong, normals): per-pixel, once "
                  "per pixel and visible patch at the mean (u,v) of its samples, or per-sample "
                  "(default per-pixel; the mesh modes always shade per sample)")
      ->check(CLI::IsMember({"per-pixel", "per-sample"}));
  cmd->add_flag("--exact-hits", args->exactHits,
                "phong, normals: move each shading point by Newton steps onto the surface point "
                "that projects exactly onto its samples' position, instead of the micropolygon's "
                "interpolated (u,v) (two Newton steps: about +15% CPU time for the default "
                "teapot)");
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
  cmd->add_flag("-q,--quiet", args->quiet, "Print nothing on success");
  cmd->footer(
      "Limits: image sides <= " + std::to_string(kMaxImageSide) +
      " pixels, <= " + std::to_string(kMaxSamplesPerPixel) +
      " samples per pixel (also in scene files), <= " + std::to_string(kMaxBptPatches) +
      " patches in a .bpt file, Bezier degree <= " + std::to_string(kMaxBezierDegree) +
      ". Exit status 1 for bad input, 2 for usage errors; the image is written to a temporary "
      "file and renamed into place, so a failed render never leaves or replaces a file.");
  return [args] { return RunRender(*args); };
}

}  // namespace patchlight
