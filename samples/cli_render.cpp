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
#include "samples/cli_region.h"
#include "samples/cli_render_args.h"
#include "samples/mpi_session.h"
#include "samples/progress_bar.h"
#include "samples/render_shared.h"

#include "render/aov.h"
#include "render/camera.h"
#include "render/io/image_io.h"
#include "render/io/oiio_module.h"
#include "render/post/error_map.h"
#include "render/renderer.h"
#include "render/scene/camera_path.h"
#include "render/scene/render_settings.h"
#include "render/scene/scene_file.h"
#include "shading/materials.h"
#include "surfaces/builtin_models.h"

#include <tbb/global_control.h>
#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <optional>
#include <span>
#include <system_error>
#include <utility>

namespace patchlight {
namespace {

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
// files read, which the image must not overwrite. Objects naming the same model with the same
// scheme share one load (instances: one PatchSet, each object its own transform), so a scene
// of many copies costs one model's memory plus its objects.
bool LoadSurfaces(const SceneFile& file, const std::string& scheme,
                  std::vector<LoadedModel>* models, std::vector<std::string>* inputs,
                  std::string* error) {
  std::map<std::pair<std::string, std::string>, size_t> loaded;  // (model, scheme) → index
  for (const ObjectDesc& desc : file.objects) {
    const ModelArgs modelArgs{.model = desc.model, .scheme = scheme.empty() ? desc.scheme : scheme};
    const auto key = std::make_pair(modelArgs.model, modelArgs.scheme);
    if (const auto found = loaded.find(key); found != loaded.end()) {
      models->push_back((*models)[found->second]);
      continue;
    }
    LoadedModel model = LoadModelFromArgs(modelArgs, error);
    if (!model.surface) return false;
    if (!IsBuiltinName(desc.model)) inputs->push_back(desc.model);
    loaded.emplace(key, models->size());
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
// known and its module loads (EXR: the OpenEXR module, TIFF: the OpenImageIO module): refused
// now rather than after the render. The error mode's colour bar needs the OpenImageIO module for
// its text too.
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

// The threads a render uses: `requested`, or with 0 the cores this process was given
// (mpirun's binding, taskset, a batch system's cgroup).
int RenderThreads(int requested) {
  return requested > 0 ? requested : AllowedCores();
}

// Renders, with a progress bar on stderr for renders over a second when it is a terminal and
// not --quiet.
RenderResult RenderImage(const ResolvedRender& render, bool quiet, std::string* error) {
  RenderOptions options = render.options;
  options.threads = RenderThreads(options.threads);
  ProgressBar progress("rendering", !quiet && ProgressBar::StderrIsTerminal());
  options.progress = [&progress](int done, int total) { progress.Update(done, total); };
  RenderResult result = Render(render.scene, options, error);
  progress.Finish();
  return result;
}

// One frame shared by the ranks of an MPI job (samples/render_shared.h); rank 0 prints every
// rank's costs unless --quiet. No progress bar: N ranks would draw over each other.
RenderResult RenderOnRanks(MpiSession& session, const ResolvedRender& render,
                           const RenderArgs& args, double loadSeconds, std::string* error) {
  RenderOptions options = render.options;
  options.threads = RenderThreads(options.threads);
  SharedRender shared = RenderSharedTiles(session, render.scene, options,
                                          *ParseWorkAssignment(args.mpiTiles), loadSeconds, error);
  if (shared.result && session.Rank() == 0 && !args.quiet)
    std::fputs(DescribeRankCosts(shared.costs).c_str(), stderr);
  return std::move(shared.result);
}

void PrintSummary(const std::string& output, const RenderOptions& options, const RenderStats& stats,
                  double writeSeconds) {
  std::fprintf(stderr,
               "patchlight: wrote %s (%dx%d, %d spp, %d patches, %d hidden and not diced, %lld "
               "micropolygons) in %.2f s, file written in %.2f s\n",
               output.c_str(), options.width, options.height, stats.samplesPerPixel, stats.patches,
               stats.patchesHidden, static_cast<long long>(stats.micropolygons), stats.totalSeconds,
               writeSeconds);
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
  if (!in.args.region.empty() &&
      !ParseRegion(in.args.region, &frame->render->options.region.emplace(), error)) {
    *error = "--region: " + *error;
    return false;
  }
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
// frame number); returns the exit status. With `ranks`, every rank of the MPI job computes a
// share of the tiles (a collective), and rank 0 writes.
int RenderFrame(const FrameInputs& in, const PreparedFrame& frame, MpiSession* ranks,
                double loadSeconds) {
  std::string error;
  const ResolvedRender& render = *frame.render;
  const std::string& output = frame.job.output;
  RenderResult result = ranks ? RenderOnRanks(*ranks, render, in.args, loadSeconds, &error)
                              : RenderImage(render, in.args.quiet, &error);
  if (ranks && ranks->Rank() != 0) return result ? 0 : 1;  // rank 0 reports
  if (!result) return Fail(error);
  // The error mode's pixels are angles: the heat map and its colour bar are drawn after.
  if (render.options.mode == RenderMode::Error &&
      !ColourErrorImage(render.options, &result, &error))
    return Fail(output + ": " + error);
  ImageMetadata metadata = Metadata(render, result.camera, in.file, in.args.model.model);
  if (!in.args.frames.empty()) metadata.attributes.push_back({"patchlight:frame", frame.job.frame});
  const auto writeStart = std::chrono::steady_clock::now();
  if (!WriteImage(output, result.image, metadata, frame.writeOptions, &error)) return Fail(error);
  const double writeSeconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - writeStart).count();
  if (!in.args.quiet) PrintSummary(output, render.options, result.stats, writeSeconds);
  if (!in.args.quiet && render.options.region)
    std::fprintf(stderr, "patchlight: region %s of the %dx%d frame\n",
                 FormatRegion(*render.options.region).c_str(), render.options.width,
                 render.options.height);
  return 0;
}

// The frames of `jobs` shared by the ranks of an MPI job, whole (dynamic: one round trip per
// frame, nothing against a frame's render); each rank renders its frames on its own cores and
// writes them. A rank whose frame fails takes no more, and every rank ends in the same
// collective, so a failure never leaves the job waiting.
int RenderFramesOnRanks(MpiSession& session, const FrameInputs& in,
                        const std::vector<FrameJob>& jobs, size_t requested) {
  const auto start = std::chrono::steady_clock::now();
  int status = 0;
  {
    SharedWork work(session, WorkAssignment::Dynamic);
    for (int i; status == 0 && (i = work.Next(int(jobs.size()))) >= 0;) {
      PreparedFrame prepared;
      std::string error;
      status = PrepareFrame(in, jobs[i], &prepared, &error) ? RenderFrame(in, prepared, nullptr, 0)
                                                            : Fail(error);
    }
    work.Finish();
  }
  const bool ok = session.AllTrue(status == 0);
  if (ok && session.Rank() == 0 && !in.args.quiet && requested > 1)
    PrintFramesSummary(
        int(jobs.size()), int(requested - jobs.size()),
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  return ok ? 0 : 1;
}

int RunRender(const RenderArgs& args) {
  MpiSession session;  // one rank unless mpirun started this process
  const auto loadStart = std::chrono::steady_clock::now();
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
  // Loading runs in parallel too (a subdivision cage's pieces and Bfr surfaces): on no more
  // threads than the render will use.
  const tbb::global_control threadLimit(tbb::global_control::max_allowed_parallelism,
                                        std::size_t(RenderThreads(settings.threads.value_or(0))));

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
  // Under mpirun every rank has listed the missing frames before any rank writes one.
  if (args.skipExisting) jobs = MissingFrames(jobs, args.quiet || session.Rank() != 0);
  session.AllTrue(true);

  // 4. Every frame is checked before the first is rendered, then each is rendered and written.
  //    Under mpirun, with at least as many frames as ranks, the ranks share the frames, each
  //    writing its own; otherwise they share each frame's tiles, rank 0 writing.
  const auto start = std::chrono::steady_clock::now();
  PreparedFrame prepared;
  for (const FrameJob& job : jobs)
    if (!PrepareFrame(frameInputs, job, &prepared, &error)) return Fail(error);
  double loadSeconds = std::chrono::duration<double>(start - loadStart).count();  // once
  if (session.Size() > 1 && jobs.size() >= size_t(session.Size()))
    return RenderFramesOnRanks(session, frameInputs, jobs, requested);
  for (const FrameJob& job : jobs) {
    if (!PrepareFrame(frameInputs, job, &prepared, &error)) return Fail(error);
    const int status =
        RenderFrame(frameInputs, prepared, session.Size() > 1 ? &session : nullptr, loadSeconds);
    if (status != 0) return status;
    loadSeconds = 0.0;
  }
  if (!args.quiet && requested > 1 && session.Rank() == 0)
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
  AddRenderFlags(cmd, args.get());
  return [args] { return RunRender(*args); };
}

}  // namespace patchlight
