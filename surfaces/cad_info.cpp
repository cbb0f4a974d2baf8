// The CAD report: parts, faces by type, loops, approximation, units and bounds.
#include "surfaces/cad_info.h"

#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <sstream>

namespace patchlight {
namespace {

std::string Num(double x) {
  std::ostringstream s;
  s.precision(6);
  s << x;
  return s.str();
}

std::string Point(glm::dvec3 p) {
  std::ostringstream s;
  s.precision(6);
  s << '(' << p.x << ", " << p.y << ", " << p.z << ')';
  return s.str();
}

// Rows of cells, each column padded to its widest cell; columns after the first right-aligned
// when `numeric` says so.
std::string Table(const std::vector<std::vector<std::string>>& rows,
                  const std::vector<bool>& numeric) {
  std::vector<size_t> width;
  for (const auto& row : rows)
    for (size_t c = 0; c < row.size(); ++c) {
      if (width.size() <= c) width.push_back(0);
      width[c] = std::max(width[c], row[c].size());
    }
  std::string out;
  for (const auto& row : rows) {
    std::string line = "  ";
    for (size_t c = 0; c < row.size(); ++c) {
      const std::string pad(width[c] - row[c].size(), ' ');
      const bool right = c < numeric.size() && numeric[c];
      if (c) line.append("  ");
      if (right) line.append(pad);
      line.append(row[c]);
      if (!right && c + 1 < row.size()) line.append(pad);
    }
    out.append(line).append("\n");
  }
  return out;
}

std::string ColorList(const std::vector<std::optional<glm::vec3>>& colors) {
  std::string s;
  for (const std::optional<glm::vec3>& c : colors) {
    if (!s.empty()) s.push_back(' ');
    s.append(c ? CadColorHex(*c) : std::string("none"));
  }
  return s;
}

std::string PartsSection(const CadModel& model, int maxRows) {
  struct Prototype {
    std::string name;
    int faces = 0, instances = 0;
    std::vector<std::optional<glm::vec3>> colors;  // distinct, first appearance first
  };
  std::map<int, Prototype> byPrototype;
  for (const CadPart& p : model.parts) {
    Prototype& t = byPrototype[p.prototype];
    t.name = p.name.empty() ? "(unnamed)" : p.name;
    t.faces = p.numFaces;
    t.instances += 1;
    if (std::find(t.colors.begin(), t.colors.end(), p.color) == t.colors.end())
      t.colors.push_back(p.color);
  }
  std::ostringstream s;
  s << "parts: " << byPrototype.size() << " part" << (byPrototype.size() == 1 ? "" : "s") << ", "
    << model.parts.size() << " occurrence" << (model.parts.size() == 1 ? "" : "s") << "\n";
  std::vector<std::vector<std::string>> rows = {{"name", "faces", "instances", "colour"}};
  int shown = 0;
  for (const auto& [id, t] : byPrototype) {
    if (shown++ == maxRows) break;
    rows.push_back(
        {t.name, std::to_string(t.faces), std::to_string(t.instances), ColorList(t.colors)});
  }
  s << Table(rows, {false, true, true, false});
  if (static_cast<int>(byPrototype.size()) > maxRows)
    s << "  ... and " << byPrototype.size() - maxRows << " more parts\n";
  if (model.parts.size() > 1) {
    s << "instances:\n";
    std::vector<std::vector<std::string>> inst = {{"path", "part", "colour"}};
    for (int k = 0; k < static_cast<int>(model.parts.size()) && k < maxRows; ++k) {
      const CadPart& p = model.parts[k];
      inst.push_back({p.path, p.name.empty() ? "(unnamed)" : p.name, ColorList({p.color})});
    }
    s << Table(inst, {false, false, false});
    if (static_cast<int>(model.parts.size()) > maxRows)
      s << "  ... and " << model.parts.size() - maxRows << " more\n";
  }
  return s.str();
}

std::string FacesSection(const CadModel& model) {
  struct Count {
    int faces = 0, reversed = 0, patches = 0, approximated = 0, failed = 0;
  };
  std::map<std::string, Count> counts;
  for (const CadFaceSummary& f : model.faces) {
    Count& c = counts[f.surfaceType];
    c.faces += 1;
    c.reversed += f.reversed;
    c.patches += f.numPatches;
    c.approximated += f.approximated;
  }
  for (const CadFailure& f : model.failures) {
    counts[f.surfaceType].faces += 1;
    counts[f.surfaceType].failed += 1;
  }
  std::vector<std::vector<std::string>> rows = {
      {"surface", "faces", "reversed", "patches", "approximated", "not converted"}};
  Count total;
  auto row = [&](const std::string& label, const Count& c) {
    rows.push_back({label, std::to_string(c.faces), std::to_string(c.reversed),
                    std::to_string(c.patches), std::to_string(c.approximated),
                    std::to_string(c.failed)});
    total.faces += c.faces;
    total.reversed += c.reversed;
    total.patches += c.patches;
    total.approximated += c.approximated;
    total.failed += c.failed;
  };
  for (const CadSurfaceTypeName& t : CadSurfaceTypes()) {
    const Count c = counts.count(t.type) ? counts.at(t.type) : Count{};
    counts.erase(t.type);
    row(t.label, c);
  }
  for (const auto& [type, c] : counts) row(type.empty() ? "unknown" : type, c);  // "none", ...
  rows.push_back({"total", std::to_string(total.faces), std::to_string(total.reversed),
                  std::to_string(total.patches), std::to_string(total.approximated),
                  std::to_string(total.failed)});
  return "faces by surface type:\n" + Table(rows, {false, true, true, true, true, true});
}

std::string SummarySection(const CadModel& model) {
  int outer = 0, inner = 0, edges = 0, seams = 0, degenerated = 0;
  for (const CadFaceSummary& f : model.faces) {
    outer += f.numLoops - f.numHoles;
    inner += f.numHoles;
    edges += f.numEdges;
    seams += f.numSeamEdges;
    degenerated += f.numDegeneratedEdges;
  }
  const double diagonal = glm::length(model.bounds.Diagonal());
  const std::string& u = model.units;
  std::string units = model.fileUnits.empty() ? std::string("none declared") : model.fileUnits;
  units += ", read in " + u;
  if (model.unitScale > 0.0)
    units += " (x" + Num(model.unitScale) + " " + u + " per file unit)";
  else if (!model.fileUnits.empty())
    units += " (scale not known)";
  std::vector<std::vector<std::string>> rows = {
      {"trimmed loops", std::to_string(outer) + " outer, " + std::to_string(inner) + " inner"},
      {"edges", std::to_string(edges) + " in loops: " + std::to_string(seams) +
                    " on seams (a seam is walked twice), " + std::to_string(degenerated) +
                    " degenerated"},
      {"approximated", std::to_string(model.NumApproximated()) + " faces, max error " +
                           Num(model.maxApproximationError) + " " + u + " (tolerance " +
                           Num(model.approximationTolerance) + " " + u + ")"},
      {"units", units},
      {"bounds", Point(model.bounds.min) + " .. " + Point(model.bounds.max) + ", diagonal " +
                     Num(diagonal) + " " + u +
                     " (OpenCASCADE's box, which tolerances scale with)"}};
  return "model:\n" + Table(rows, {false, false});
}

}  // namespace

const std::vector<CadSurfaceTypeName>& CadSurfaceTypes() {
  static const std::vector<CadSurfaceTypeName> types = {
      {"plane", "plane"},         {"cylinder", "cylinder"}, {"cone", "cone"},
      {"sphere", "sphere"},       {"torus", "torus"},       {"revolution", "revolution"},
      {"extrusion", "extrusion"}, {"bspline", "B-spline"},  {"bezier", "Bezier"},
      {"offset", "offset"},       {"other", "other"}};
  return types;
}

std::string CadColorHex(glm::vec3 linear) {
  auto encode = [](float c) {
    c = std::clamp(c, 0.0f, 1.0f);
    const float s = c <= 0.0031308f ? 12.92f * c : 1.055f * std::pow(c, 1.0f / 2.4f) - 0.055f;
    return static_cast<int>(std::lround(s * 255.0f));
  };
  char text[8];
  std::snprintf(text, sizeof text, "#%02x%02x%02x", encode(linear.r), encode(linear.g),
                encode(linear.b));
  return text;
}

std::string FormatCadInfo(const CadModel& model, int maxInstances) {
  return PartsSection(model, maxInstances) + FacesSection(model) + SummarySection(model);
}

}  // namespace patchlight
