// patchlight_tile_costs: the measured cost map that bench/scaling_sim.py simulates ranks from.
//
//   patchlight_tile_costs INPUT OUT_PREFIX [--size WxH] [--spp N] [--tile-size T] [--repeat R]
//
// INPUT is what `patchlight render` takes: a model ("builtin:teapot", a .bpt/.obj/.step path)
// or a .json scene, loaded, resolved and rendered the same way (the command line's layers of
// settings are only --size, --spp and --tile-size here). Every render runs in ONE thread, so a
// tile's time is what one core of a rank spends on it, free of the other thread's contention.
// The render repeats R times (default 3) and each number written is the median over them: the
// machine is shared, and a median per tile keeps one disturbed repetition out of the map.
//
// Writes three CSV files:
//   OUT_PREFIX.tiles.csv    tile,tx,ty,x0,y0,width,height,seconds,cpu_seconds,samples_shaded,
//                           overlaps (seconds: wall; cpu_seconds: the thread's CPU time)
//   OUT_PREFIX.patches.csv  patch,tx0,ty0,tx1,ty1,micropolygons  (tiles reached, inclusive;
//                           tx0 > tx1 for a patch culled or reaching no tile)
//   OUT_PREFIX.summary.csv  key,value: the scene's fixed costs in seconds (load: scene file and
//                           models; setup: Render's work outside the tile pass, i.e. framing,
//                           lights, bounding and binning, image allocation; dice (done inside the
//                           tile pass, taken out of the tiles' costs); write_png: encoding
//                           and writing the 8-bit PNG, what rank 0 does once), the tile pass's
//                           wall time, Render's wall and CPU seconds, the fixed steps' CPU
//                           seconds (*_cpu_seconds), image size, spp, tile size, filter
//                           margin, counts.
// Timings are for the figures of docs/cluster.md, never for tests.
#include "render/film.h"
#include "render/io/image_io.h"
#include "render/renderer.h"
#include "render/scene/render_settings.h"
#include "render/scene/scene_file.h"
#include "surfaces/model_loader.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <sys/resource.h>

namespace patchlight {
namespace {

using Clock = std::chrono::steady_clock;

double Since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

// CPU seconds of this process (user + system): with one render thread, what it really ran.
double CpuSeconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return double(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         1e-6 * double(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

struct Args {
  std::string input, prefix;
  int width = 1920, height = 1080, spp = 16, tileSize = 32, repeat = 3;
};

bool ParseArgs(int argc, char** argv, Args* a, std::string* error) {
  std::vector<std::string> positional;
  for (int i = 1; i < argc; ++i) {
    const std::string flag = argv[i];
    if (flag.rfind("--", 0) != 0) {
      positional.push_back(flag);
      continue;
    }
    if (i + 1 >= argc) {
      *error = flag + ": expected a value";
      return false;
    }
    const std::string value = argv[++i];
    if (flag == "--size") {
      if (std::sscanf(value.c_str(), "%dx%d", &a->width, &a->height) != 2) {
        *error = "--size " + value + ": expected WIDTHxHEIGHT";
        return false;
      }
    } else if (flag == "--spp") {
      a->spp = std::atoi(value.c_str());
    } else if (flag == "--tile-size") {
      a->tileSize = std::atoi(value.c_str());
    } else if (flag == "--repeat") {
      a->repeat = std::max(1, std::atoi(value.c_str()));
    } else {
      *error = flag + ": unknown option (expected --size, --spp, --tile-size, --repeat)";
      return false;
    }
  }
  if (positional.size() != 2) {
    *error = "expected INPUT OUT_PREFIX";
    return false;
  }
  a->input = positional[0];
  a->prefix = positional[1];
  return true;
}

// The scene as `patchlight render INPUT` resolves it (samples/cli_render.cpp: ReadInput,
// LoadSurfaces, Resolve), with this program's size, spp and tile size over it.
std::optional<ResolvedRender> LoadScene(const Args& a, std::string* error) {
  std::optional<SceneFile> file;
  if (std::filesystem::path(a.input).extension() == ".json") {
    file = ReadSceneFile(a.input, error);
    if (!file) return std::nullopt;
  } else {
    file.emplace();
    ObjectDesc only;
    only.model = a.input;
    file->objects.push_back(only);
  }
  std::vector<std::shared_ptr<const PatchSet>> surfaces;
  // One load per (model, scheme), shared by the objects naming it, as the command line does.
  std::map<std::pair<std::string, std::string>, std::shared_ptr<const PatchSet>> loaded;
  for (const ObjectDesc& desc : file->objects) {
    std::shared_ptr<const PatchSet>& shared = loaded[{desc.model, desc.scheme}];
    if (!shared) {
      LoadedModel model = LoadModel(desc.model, ModelLoadOptions{.scheme = desc.scheme}, error);
      if (!model.surface) return std::nullopt;
      shared = model.surface;
    }
    surfaces.push_back(shared);
  }
  RenderSettings settings = file->settings;
  settings.width = a.width;
  settings.height = a.height;
  settings.samplesPerPixel = a.spp;
  settings.tileSize = a.tileSize;
  settings.threads = 1;
  return Resolve(settings, file->materials, file->objects, surfaces);
}

// Writes `text` to `path` through a temporary file renamed into place.
bool WriteFile(const std::string& path, const std::string& text, std::string* error) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary);
    out << text;
    if (!out) {
      *error = tmp + ": cannot write";
      return false;
    }
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) *error = path + ": " + ec.message();
  return !ec;
}

int Run(const Args& a) {
  std::string error;
  auto fail = [&] {
    std::fprintf(stderr, "patchlight_tile_costs: %s\n", error.c_str());
    return 1;
  };
  std::vector<double> load, setup, dice, pass, write, wall, cpu;
  std::vector<double> loadCpu, writeCpu, fixedCpu;  // fixedCpu: Render's CPU outside the tiles
  std::vector<std::vector<double>> tileSeconds, tileCpu;
  RenderResult last;
  RenderOptions options;
  const std::string png =
      (std::filesystem::temp_directory_path() / "patchlight_tile_costs.png").string();
  for (int r = 0; r < a.repeat; ++r) {
    const Clock::time_point t0 = Clock::now();
    const double loadCpu0 = CpuSeconds();
    std::optional<ResolvedRender> scene = LoadScene(a, &error);
    if (!scene) return fail();
    load.push_back(Since(t0));
    loadCpu.push_back(CpuSeconds() - loadCpu0);
    options = scene->options;
    options.recordCosts = true;
    const double cpu0 = CpuSeconds();
    last = Render(scene->scene, options, &error);
    cpu.push_back(CpuSeconds() - cpu0);
    if (!last) return fail();
    const RenderStats& s = last.stats;
    wall.push_back(s.totalSeconds);
    dice.push_back(s.diceSeconds);
    pass.push_back(s.tilesSeconds);
    // Patches are diced inside the tile pass, by the first tile that needs each: the map keeps
    // dicing apart (dice_seconds, shared out by micropolygons over the tiles a patch reaches),
    // so a tile's cost is its rasterize, shade and filter steps, and the set-up is what Render
    // did outside the tile pass (bounding and binning the patches among it).
    setup.push_back(s.totalSeconds - s.tilesSeconds);
    tileSeconds.resize(s.tileCosts.size());
    tileCpu.resize(s.tileCosts.size());
    double sumTileCpu = 0.0;
    for (size_t t = 0; t < s.tileCosts.size(); ++t) {
      const TileCost& c = s.tileCosts[t];
      // The thread's CPU time has no dicing split of its own: dicing's share of the wall time.
      const double diceShare = c.seconds > 0.0 ? std::min(1.0, c.diceSeconds / c.seconds) : 0.0;
      tileSeconds[t].push_back(c.seconds - c.diceSeconds);
      tileCpu[t].push_back(c.cpuSeconds * (1.0 - diceShare));
      sumTileCpu += c.cpuSeconds * (1.0 - diceShare);
    }
    fixedCpu.push_back(cpu.back() - sumTileCpu);
    const Clock::time_point tw = Clock::now();
    const double writeCpu0 = CpuSeconds();
    ImageWriteOptions writeOptions;
    writeOptions.threads = 1;
    if (!WriteImage(png, last.image, ImageMetadata{}, writeOptions, &error)) return fail();
    write.push_back(Since(tw));
    writeCpu.push_back(CpuSeconds() - writeCpu0);
  }
  std::filesystem::remove(png);
  const RenderStats& s = last.stats;

  std::string tiles = "tile,tx,ty,x0,y0,width,height,seconds,cpu_seconds,samples_shaded,overlaps\n";
  const int w = last.image.width, h = last.image.height, T = s.tileSize;
  char line[256];
  for (size_t t = 0; t < s.tileCosts.size(); ++t) {
    const int tx = int(t) % s.tilesX, ty = int(t) / s.tilesX;
    const int x0 = tx * T, y0 = ty * T;
    std::snprintf(line, sizeof line, "%zu,%d,%d,%d,%d,%d,%d,%.9f,%.9f,%lld,%lld\n", t, tx, ty, x0,
                  y0, std::min(T, w - x0), std::min(T, h - y0), Median(tileSeconds[t]),
                  Median(tileCpu[t]), static_cast<long long>(s.tileCosts[t].samplesShaded),
                  static_cast<long long>(s.tileCosts[t].overlaps));
    tiles += line;
  }
  std::string patches = "patch,tx0,ty0,tx1,ty1,micropolygons\n";
  for (size_t p = 0; p < s.patchTiles.size(); ++p) {
    const PatchTiles& q = s.patchTiles[p];
    std::snprintf(line, sizeof line, "%zu,%d,%d,%d,%d,%lld\n", p, q.tx0, q.ty0, q.tx1, q.ty1,
                  static_cast<long long>(q.micropolygons));
    patches += line;
  }
  FilterTable filter;
  if (!FilterTable::Create(options.filter, options.filterWidth, &filter, &error)) return fail();
  std::string summary = "key,value\n";
  auto add = [&](const char* key, double value) {
    std::snprintf(line, sizeof line, "%s,%.9g\n", key, value);
    summary += line;
  };
  summary += "input," + std::filesystem::path(a.input).filename().string() + "\n";
  add("width", w);
  add("height", h);
  add("spp", s.samplesPerPixel);
  add("tile_size", T);
  add("tiles_x", s.tilesX);
  add("tiles", double(s.tileCosts.size()));
  add("margin", filter.Margin());
  add("patches", s.patches);
  add("patches_culled", s.patchesCulled);
  add("micropolygons", double(s.micropolygons));
  add("samples_shaded", double(s.samplesShaded));
  add("repeat", a.repeat);
  add("load_seconds", Median(load));
  add("setup_seconds", Median(setup));
  add("dice_seconds", Median(dice));
  add("tile_pass_seconds", Median(pass));
  add("write_png_seconds", Median(write));
  // Render's wall and CPU time: on a shared machine the thread is off its core part of the
  // time, and cpu/wall says how much (bench/scaling_sim.py can scale the map by it).
  add("render_wall_seconds", Median(wall));
  add("render_cpu_seconds", Median(cpu));
  // CPU seconds of the fixed steps: load and write measured; Render's CPU time outside the
  // tiles split between dicing and the rest of the set-up in proportion to their wall times.
  const double diceShare = Median(dice) / std::max(1e-12, Median(dice) + Median(setup));
  add("load_cpu_seconds", Median(loadCpu));
  add("dice_cpu_seconds", Median(fixedCpu) * diceShare);
  add("setup_cpu_seconds", Median(fixedCpu) * (1.0 - diceShare));
  add("write_png_cpu_seconds", Median(writeCpu));
  if (!WriteFile(a.prefix + ".tiles.csv", tiles, &error) ||
      !WriteFile(a.prefix + ".patches.csv", patches, &error) ||
      !WriteFile(a.prefix + ".summary.csv", summary, &error))
    return fail();
  return 0;
}

}  // namespace
}  // namespace patchlight

int main(int argc, char** argv) {
  patchlight::Args args;
  std::string error;
  if (!patchlight::ParseArgs(argc, argv, &args, &error)) {
    std::fprintf(stderr, "patchlight_tile_costs: %s\n", error.c_str());
    return 2;
  }
  return patchlight::Run(args);
}
