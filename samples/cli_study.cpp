// patchlight study MODEL: how far mesh-derived normals are from the exact ones, per level,
// method and site, with convergence orders.
//
// Everything is computed before anything is written; the CSV and JSON files are written to a
// temporary file beside the target and renamed into place, so a failure never leaves a partial
// file or replaces a good one.
#include "samples/cli.h"
#include "samples/cli_cad_mesh.h"
#include "samples/cli_model.h"

#include "surfaces/cad_mesh_study.h"
#include "surfaces/cad_reader.h"
#include "surfaces/normal_study.h"
#include "surfaces/subdivision_surface.h"

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <set>

namespace patchlight {
namespace {

struct StudyArgs {
  ModelArgs model;
  std::vector<int> levels{8, 16, 32, 64};
  bool levelsGiven = false;  // --levels on the command line (with --refine: run both studies)
  std::vector<int> refine;   // refinement levels k of the refined-cage study; empty: none
  std::vector<std::string> methods;
  std::vector<double> deflections = kDefaultCadStudyDeflections;  // CAD files: OpenCASCADE's mesh
  bool deflectionsGiven = false;
  double jitter = 0.0;
  std::uint64_t seed = 1;
  int samplesPerTriangle = 4;
  std::string csvFile;
  std::string jsonFile;
  bool quiet = false;
};

// Writes `text` to `path` through a temporary in the same directory and a rename (atomic on
// POSIX file systems); false and *error on any failure, with the temporary removed.
bool WriteFileAtomically(const std::string& path, const std::string& text, std::string* error) {
  const std::string temp = path + ".tmp." + std::to_string(::getpid());
  {
    std::ofstream out(temp, std::ios::binary | std::ios::trunc);
    if (!out) {
      *error = path + ": cannot open '" + temp + "' for writing";
      return false;
    }
    out << text;
    out.flush();
    if (!out) {
      *error = path + ": write failed";
      out.close();
      std::remove(temp.c_str());
      return false;
    }
  }
  std::error_code ec;
  std::filesystem::rename(temp, path, ec);
  if (ec) {
    *error = path + ": cannot rename the temporary into place: " + ec.message();
    std::remove(temp.c_str());
    return false;
  }
  return true;
}

std::string FormatOrder(const ConvergenceOrder& o, const std::optional<double>& order) {
  if (o.exact) return "exact";
  if (!order) return "-";
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.3f", *order);
  return buffer;
}

void PrintTable(const StudyResult& result, const std::string& model, const StudyArgs& args) {
  std::printf("study of %s: jitter %.3g h, seed %llu, %d interior samples per triangle\n",
              model.c_str(), args.jitter, static_cast<unsigned long long>(args.seed),
              args.samplesPerTriangle);
  if (!args.refine.empty())
    std::printf(
        "refined:<method> rows: the level-k refined control cage against the limit normals, "
        "level = 2^k\n");
  std::printf("%6s  %-22s %-16s %9s %12s %12s %12s %12s\n", "level", "method", "site", "count",
              "max_deg", "rms_deg", "mean_deg", "p99_deg");
  for (const StudyRow& r : result.rows) {
    std::printf("%6d  %-22s %-16s %9lld %12.4e %12.4e %12.4e %12.4e\n", r.level,
                StudyMethodLabel(r.source, r.method).c_str(),
                std::string(StudySiteName(r.site)).c_str(), static_cast<long long>(r.stats.count),
                r.stats.maxDeg, r.stats.rmsDeg, r.stats.meanDeg, r.stats.p99Deg);
  }
  std::printf(
      "\nconvergence order p (error ~ N^-p; least-squares slope of log(error) vs log(N), "
      "negated)\n");
  std::printf("%-22s %-16s %6s %10s %10s\n", "method", "site", "levels", "rms_order", "max_order");
  for (const ConvergenceOrder& o : result.orders) {
    std::printf("%-22s %-16s %6d %10s %10s\n", StudyMethodLabel(o.source, o.method).c_str(),
                std::string(StudySiteName(o.site)).c_str(), o.numLevels,
                FormatOrder(o, o.rmsOrder).c_str(), FormatOrder(o, o.maxOrder).c_str());
  }
}

void PrintCadTable(const CadStudyResult& result, const std::string& model,
                   const CadStudyOptions& options) {
  std::printf(
      "study of %s: OpenCASCADE's mesh (BRepMesh_IncrementalMesh, angular deflection %.3g rad) "
      "against the exact normals, seed %llu, %d interior samples per triangle\n",
      model.c_str(), options.mesh.angularDeflection, static_cast<unsigned long long>(options.seed),
      options.samplesPerTriangle);
  if (result.facesWithoutMesh + result.facesNotConverted > 0)
    std::printf("skipped: %d faces without a mesh, %d meshed faces not converted\n",
                result.facesWithoutMesh, result.facesNotConverted);
  std::printf("%10s  %-10s %-16s %9s %12s %12s %12s %12s %9s %12s\n", "deflection", "face_type",
              "site", "count", "max_deg", "rms_deg", "mean_deg", "p99_deg", "triangles",
              "max_dist_rel");
  for (const CadStudyRow& r : result.rows)
    std::printf("%10.3g  %-10s %-16s %9lld %12.4e %12.4e %12.4e %12.4e %9lld %12.4e\n",
                r.deflection, r.faceType.c_str(), r.site.c_str(),
                static_cast<long long>(r.stats.count), r.stats.maxDeg, r.stats.rmsDeg,
                r.stats.meanDeg, r.stats.p99Deg, static_cast<long long>(r.triangles),
                r.maxDistance);
  std::printf(
      "\norder p (error ~ deflection^p; least-squares slope of log(error) vs log(deflection))\n");
  std::printf("%-10s %-16s %11s %10s %10s\n", "face_type", "site", "deflections", "rms_order",
              "max_order");
  auto format = [](const std::optional<double>& p) {
    char buffer[32];
    if (!p) return std::string("-");
    std::snprintf(buffer, sizeof buffer, "%.3f", *p);
    return std::string(buffer);
  };
  for (const CadStudyOrder& o : result.orders)
    std::printf("%-10s %-16s %11d %10s %10s\n", o.faceType.c_str(), o.site.c_str(),
                o.numDeflections, format(o.rmsOrder).c_str(), format(o.maxOrder).c_str());
}

// A CAD file without --levels: OpenCASCADE's own mesh at each deflection against the exact
// surface (surfaces/cad_mesh_study.h).
int RunCadStudy(const StudyArgs& args) {
  if (!args.refine.empty() || !args.methods.empty() || args.jitter != 0.0)
    return Fail(
        "--refine, --methods and --jitter study patchlight's own grid meshes: give --levels to "
        "study those on a CAD file (without it, study compares OpenCASCADE's mesh)");
  for (double d : args.deflections)
    if (std::string why = CheckDeflection("--deflections", d); !why.empty()) return Fail(why);
  if (args.deflections.empty()) return Fail("--deflections: expected at least one value");
  if (args.samplesPerTriangle < 0)
    return Fail("--samples: expected a count >= 0, got " + std::to_string(args.samplesPerTriangle));
  CadStudyOptions options;
  options.mesh.deflections = args.deflections;
  options.seed = args.seed;
  options.samplesPerTriangle = args.samplesPerTriangle;
  std::string error;
  std::optional<CadModel> model = ReadCadFile(args.model.model, CadReadOptions{}, &error);
  if (!model) return Fail(error);
  CadStudyResult result;
  if (!RunCadMeshStudy(args.model.model, *model, options, &result, &error)) return Fail(error);
  if (!args.csvFile.empty() &&
      !WriteFileAtomically(args.csvFile, CadStudyCsv(result, args.model.model), &error))
    return Fail(error);
  if (!args.jsonFile.empty() &&
      !WriteFileAtomically(args.jsonFile, CadStudyJson(result, args.model.model, options), &error))
    return Fail(error);
  if (!args.quiet) PrintCadTable(result, args.model.model, options);
  return std::fflush(stdout) == 0 ? 0 : Fail("cannot write to standard output");
}

int RunStudy(const StudyArgs& args) {
  if (IsCadFileName(args.model.model) && !args.levelsGiven) return RunCadStudy(args);
  if (args.deflectionsGiven)
    return Fail("--deflections: only for a CAD file studied without --levels (OpenCASCADE's mesh)");
  StudyOptions options;
  options.levels = args.levels;
  options.jitter = args.jitter;
  options.seed = args.seed;
  options.samplesPerTriangle = args.samplesPerTriangle;
  if (!args.methods.empty()) {
    options.methods.clear();
    std::set<NormalMethod> seen;
    for (const std::string& name : args.methods) {
      std::optional<NormalMethod> m = ParseNormalMethod(name);
      if (!m) {
        std::string valid;
        for (NormalMethod k : AllNormalMethods())
          valid += (valid.empty() ? "" : ", ") + std::string(NormalMethodName(k));
        return Fail("--methods: unknown method '" + name + "', expected one of " + valid);
      }
      if (seen.insert(*m).second) options.methods.push_back(*m);
    }
  }
  for (int level : options.levels)
    if (level < 1 || level > kMaxMeshLevel)
      return Fail("--levels: " + std::to_string(level) + " is out of range, expected 1.." +
                  std::to_string(kMaxMeshLevel));
  if (!(args.jitter >= 0.0 && args.jitter < 0.25))
    return Fail("--jitter: expected 0 <= H < 0.25 (in units of the grid step h), got " +
                std::to_string(args.jitter));
  if (args.samplesPerTriangle < 0)
    return Fail("--samples: expected a count >= 0, got " + std::to_string(args.samplesPerTriangle));
  for (int k : args.refine)
    if (k < 0 || k > kMaxRefineLevel)
      return Fail("--refine: " + std::to_string(k) + " is out of range, expected 0.." +
                  std::to_string(kMaxRefineLevel) + " (uniform refinements of the cage)");

  std::string error;
  LoadedModel model = LoadModelFromArgs(args.model, &error);
  if (!model.surface) return Fail(error);

  StudyResult result;
  // The limit-tessellation study runs unless --refine alone was given.
  const bool limitStudy = args.refine.empty() || args.levelsGiven;
  if (limitStudy && !RunNormalStudy(*model.surface, options, &result, &error)) return Fail(error);
  if (!args.refine.empty()) {
    auto subdiv = std::dynamic_pointer_cast<const SubdivisionSurface>(model.surface);
    if (!subdiv)
      return Fail("--refine: " + model.source + " is a " + model.kind +
                  " model, not a subdivision cage (only an OBJ of polygons alone has one)");
    if (!RunRefinedCageStudy(*subdiv, args.refine, options.methods, &result, &error))
      return Fail("--refine: " + error);
  }

  if (!args.csvFile.empty() &&
      !WriteFileAtomically(args.csvFile, StudyCsv(result, model.source), &error))
    return Fail(error);
  if (!args.jsonFile.empty() &&
      !WriteFileAtomically(args.jsonFile, StudyJson(result, model.source, options), &error))
    return Fail(error);
  if (!args.quiet) PrintTable(result, model.source, args);
  return std::fflush(stdout) == 0 ? 0 : Fail("cannot write to standard output");
}

}  // namespace

CommandRunner AddStudyCommand(CLI::App& app) {
  auto args = std::make_shared<StudyArgs>();
  CLI::App* cmd = app.add_subcommand(
      "study",
      "Normal-accuracy study: tessellate every patch on an N x N grid, weld the seams, estimate "
      "vertex normals by each method and report the angle to the exact normal (degrees) at "
      "mesh vertices, boundary and near-degenerate vertices, and interior sample points, with "
      "the convergence order over the levels. For a subdivision cage, --refine K,... studies the "
      "control cage refined K times against the exact limit normals (rows 'refined:<method>'). "
      "A CAD file (.step, .iges, .brep) without --levels studies OpenCASCADE's own mesh instead: "
      "BRepMesh_IncrementalMesh at each --deflections value (angular deflection 0.5 rad), its "
      "node normals against the exact ones at mesh vertices, face boundaries and interior "
      "samples (the blended normal against the exact normal at the blended (U,V), and at the "
      "closest surface point), per face type; the CSV then has the columns model,deflection,"
      "method,face_type,site,count,max_deg,rms_deg,mean_deg,p99_deg,triangles,max_dist_rel.");
  AddModelOptions(cmd, &args->model, /*modelRequired=*/true);
  CLI::Option* levels =
      cmd->add_option("--levels", args->levels, "Grid cells per patch edge, e.g. 8,16,32,64")
          ->delimiter(',')
          ->capture_default_str();
  cmd->add_option("--refine", args->refine,
                  "Subdivision cages only: also (or, without --levels, only) study the control "
                  "cage refined uniformly K times, e.g. 1,2,3,4 (0.." +
                      std::to_string(kMaxRefineLevel) + ", at most " +
                      std::to_string(kMaxRefinedFaces) +
                      " refined faces): each vertex's normal by every method against the "
                      "exact limit normal at its limit point. Rows have method "
                      "'refined:<method>', level 2^K (cells per base-face edge, so orders read "
                      "as for --levels), and sites vertex (regular), extraordinary, boundary "
                      "(boundary, hole, crease or corner)")
      ->delimiter(',');
  cmd->add_option("--methods", args->methods,
                  "Comma-separated methods: face, uniform, area, angle, max, inv-edge, "
                  "sqrt-inv-edge (default: all)")
      ->delimiter(',');
  CLI::Option* deflections =
      cmd->add_option("--deflections", args->deflections,
                      "CAD files: OpenCASCADE's linear deflections, fractions of the model's "
                      "bounding-box diagonal, e.g. 1e-2,3e-3,1e-3,3e-4")
          ->delimiter(',')
          ->capture_default_str();
  cmd->add_option("--jitter", args->jitter,
                  "Move interior grid points by up to H*h in u and v (seeded; 0 <= H < 0.25)")
      ->capture_default_str();
  cmd->add_option("--seed", args->seed, "Seed of the jitter and the interior sample points")
      ->capture_default_str();
  cmd->add_option("--samples", args->samplesPerTriangle, "Interior sample points per triangle")
      ->capture_default_str();
  cmd->add_option("--csv", args->csvFile,
                  "Write model,level,method,site,count,max_deg,rms_deg,mean_deg,p99_deg");
  cmd->add_option("--json", args->jsonFile, "Write the rows and convergence orders as JSON");
  cmd->add_flag("--quiet,-q", args->quiet, "Print nothing on standard output");
  return [args, levels, deflections] {
    args->levelsGiven = levels->count() > 0;
    args->deflectionsGiven = deflections->count() > 0;
    return RunStudy(*args);
  };
}

}  // namespace patchlight
