// patchlight — surfaces: the `info` report of a CAD model: its parts, faces by surface type,
// trim loops, approximated faces, units and bounds, as aligned tables.
#pragma once

#include "surfaces/cad_reader.h"

#include <glm/vec3.hpp>

#include <string>
#include <vector>

namespace patchlight {

/// The surface types in the report's order, as the module names them ("plane", ..., "bspline",
/// "bezier", "offset", "other"), and the label printed for each ("B-spline", ...).
struct CadSurfaceTypeName {
  const char* type;
  const char* label;
};
const std::vector<CadSurfaceTypeName>& CadSurfaceTypes();

/// A linear RGB colour as the sRGB hex triple a CAD user knows from the file ("#ff0000").
std::string CadColorHex(glm::vec3 linear);

/// The report, several lines ending in '\n'. Instance paths are listed up to `maxInstances`
/// occurrences (then a count of the rest), the parts table up to as many rows.
std::string FormatCadInfo(const CadModel& model, int maxInstances = 20);

}  // namespace patchlight
