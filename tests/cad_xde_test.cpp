// Parts, names, colours and placements of CAD files (the module's XDE reading) against XDE read
// directly in the test, walked another way (recursion over GetComponents / GetReferredShape,
// locations multiplied here, colours found by shape through XCAFDoc_ColorTool); `info`'s counts
// against OpenCASCADE's topology explorers; and the coloured render through the program.
//
// The test part is tests/data/cad/linkage.step (tests/tools/make_cad_assembly.cpp): a nested
// assembly with part, instance, inherited and face colours and rotated placements.
// Tolerances: positions within 1e-9 of the model's diagonal (the converted faces are exact,
// cad_reader_test), colours within 1e-6 (one float rounding of XDE's doubles).
#include "surfaces/cad_info.h"
#include "surfaces/cad_reader.h"
#include "tests/cad_test_data.h"

#include "render/image.h"
#include "render/io/image_io.h"
#include "render/io/oiio_module.h"
#include "tests/test_output.h"

#include <BRepTools.hxx>
#include <BRep_Tool.hxx>
#include <GeomAdaptor_Surface.hxx>
#include <Geom_RectangularTrimmedSurface.hxx>
#include <Geom_Surface.hxx>
#include <IGESCAFControl_Reader.hxx>
#include <Quantity_Color.hxx>
#include <STEPCAFControl_Reader.hxx>
#include <TDF_LabelSequence.hxx>
#include <TDataStd_Name.hxx>
#include <TDocStd_Document.hxx>
#include <TopExp_Explorer.hxx>
#include <TopoDS.hxx>
#include <TopoDS_Edge.hxx>
#include <TopoDS_Face.hxx>
#include <XCAFApp_Application.hxx>
#include <XCAFDoc_ColorTool.hxx>
#include <XCAFDoc_DocumentTool.hxx>
#include <XCAFDoc_ShapeTool.hxx>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>

#include <algorithm>
#include <cstdlib>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace patchlight {
namespace {

const bool kOiioModuleNamed = [] {
  setenv(kOiioModuleEnv, PATCHLIGHT_TEST_OIIO_MODULE, 0);
  return true;
}();

CadModel Read(const char* name) {
  std::string error;
  std::optional<CadModel> m = ReadCadFile(CadTestPart(name), CadReadOptions{}, &error);
  EXPECT_TRUE(m) << error;
  return m ? std::move(*m) : CadModel{};
}

std::string Name(const TDF_Label& l) {
  Handle(TDataStd_Name) n;
  return l.FindAttribute(TDataStd_Name::GetID(), n) ? TCollection_AsciiString(n->Get()).ToCString()
                                                    : "";
}

glm::vec3 Rgb(const Quantity_Color& c) {
  return glm::vec3(float(c.Red()), float(c.Green()), float(c.Blue()));  // linear (7.5+)
}

std::optional<glm::vec3> ColorOf(const Handle(XCAFDoc_ColorTool) & tool, const TDF_Label& l) {
  Quantity_Color c;
  if (tool->GetColor(l, XCAFDoc_ColorSurf, c) || tool->GetColor(l, XCAFDoc_ColorGen, c))
    return Rgb(c);
  return std::nullopt;
}

std::optional<glm::vec3> ShapeColor(const Handle(XCAFDoc_ColorTool) & tool, const TopoDS_Shape& s) {
  Quantity_Color c;
  if (tool->GetColor(s, XCAFDoc_ColorSurf, c) || tool->GetColor(s, XCAFDoc_ColorGen, c))
    return Rgb(c);
  return std::nullopt;
}

// One leaf of the assembly, as the oracle sees it.
struct Occurrence {
  std::string name, path;
  std::optional<glm::vec3> color;
  gp_Trsf placement;
  TopoDS_Shape part;  // as stored, its own top location dropped
};

struct Oracle {
  Handle(TDocStd_Document) doc;
  Handle(XCAFDoc_ShapeTool) shapes;
  Handle(XCAFDoc_ColorTool) colors;
  std::vector<Occurrence> leaves;

  explicit Oracle(const std::string& path) {
    XCAFApp_Application::GetApplication()->NewDocument("MDTV-XCAF", doc);
    if (path.ends_with(".igs")) {
      IGESCAFControl_Reader r;
      Load(r, path);
    } else {
      STEPCAFControl_Reader r;
      Load(r, path);
    }
    shapes = XCAFDoc_DocumentTool::ShapeTool(doc->Main());
    colors = XCAFDoc_DocumentTool::ColorTool(doc->Main());
    TDF_LabelSequence roots;
    shapes->GetFreeShapes(roots);
    for (int i = 1; i <= roots.Length(); ++i) Walk(roots(i), "", std::nullopt, gp_Trsf());
  }
  ~Oracle() { XCAFApp_Application::GetApplication()->Close(doc); }

  template <typename Reader>
  void Load(Reader& r, const std::string& path) {
    r.SetColorMode(true);
    r.SetNameMode(true);
    EXPECT_EQ(r.ReadFile(path.c_str()), IFSelect_RetDone);
    EXPECT_TRUE(r.Transfer(doc));
  }

  // Deeper levels win; an instance's colour over what it refers to.
  void Walk(const TDF_Label& label, const std::string& parent, std::optional<glm::vec3> color,
            const gp_Trsf& above) {
    TDF_Label ref = label;
    if (XCAFDoc_ShapeTool::IsReference(label)) XCAFDoc_ShapeTool::GetReferredShape(label, ref);
    if (auto c = ColorOf(colors, ref)) color = c;
    if (ref != label) {
      if (auto c = ColorOf(colors, label)) color = c;
    }
    std::string name = Name(label).empty() ? Name(ref) : Name(label);
    const std::string path = parent.empty() ? name : parent + "/" + name;
    const gp_Trsf placement = above * XCAFDoc_ShapeTool::GetLocation(label).Transformation();
    if (XCAFDoc_ShapeTool::IsAssembly(ref)) {
      TDF_LabelSequence components;
      XCAFDoc_ShapeTool::GetComponents(ref, components);
      for (int i = 1; i <= components.Length(); ++i) Walk(components(i), path, color, placement);
      return;
    }
    leaves.push_back({Name(ref), path, color, placement,
                      XCAFDoc_ShapeTool::GetShape(ref).Located(TopLoc_Location())});
  }

  // A face's colour: its own, else that of a shell, then a solid of its part holding it, else
  // its occurrence's.
  std::optional<glm::vec3> FaceColor(const Occurrence& o, const TopoDS_Face& f) {
    if (auto c = ShapeColor(colors, f)) return c;
    for (TopAbs_ShapeEnum type : {TopAbs_SHELL, TopAbs_SOLID})
      for (TopExp_Explorer s(o.part, type); s.More(); s.Next())
        for (TopExp_Explorer g(s.Current(), TopAbs_FACE); g.More(); g.Next())
          if (g.Current().IsSame(f) && !s.Current().IsSame(o.part))  // the part is no sub-shape
            if (auto c = ShapeColor(colors, s.Current())) return c;
    return o.color;
  }
};

void ExpectColor(const std::optional<glm::vec3>& got, const std::optional<glm::vec3>& want,
                 const std::string& what) {
  ASSERT_EQ(got.has_value(), want.has_value()) << what;
  if (got) {
    EXPECT_LE(glm::length(*got - *want), 1e-6f) << what;
  }
}

// Every part occurrence and face of `name` against the oracle: names, paths, colours, and the
// placement at the centre of every patch.
void CheckAgainstXde(const CadModel& m, const char* name) {
  Oracle xde(CadTestPart(name));
  ASSERT_EQ(m.parts.size(), xde.leaves.size());
  const double diag = glm::length(m.bounds.Diagonal());
  int face = 0;
  for (size_t k = 0; k < m.parts.size(); ++k) {
    const CadPart& p = m.parts[k];
    const Occurrence& o = xde.leaves[k];
    EXPECT_EQ(p.name, o.name);
    EXPECT_EQ(p.path, o.path);
    ExpectColor(p.color, o.color, p.path);
    int faces = 0;
    for (TopExp_Explorer x(o.part, TopAbs_FACE); x.More(); x.Next(), ++faces, ++face) {
      const TopoDS_Face f = TopoDS::Face(x.Current());
      ASSERT_LT(face, int(m.faces.size()));
      EXPECT_EQ(m.faces[face].part, int(k));
      ExpectColor(m.faces[face].color, xde.FaceColor(o, f),
                  p.path + " face " + std::to_string(faces));
      TopLoc_Location loc;
      const Handle(Geom_Surface) s = BRep_Tool::Surface(f, loc);
      const gp_Trsf t = o.placement * loc.Transformation();
      for (int patch = 0; patch < m.surface->NumPatches(); ++patch) {
        if (m.patchFace[patch] != face) continue;
        const glm::dvec2 uv = m.surface->Trim(patch)->faceFromPatch.Apply({0.5, 0.5});
        const gp_Pnt want = s->Value(uv.x, uv.y).Transformed(t);
        const glm::dvec3 got = m.surface->EvaluateOne(patch, {0.5, 0.5}).P;
        EXPECT_LE(glm::length(got - glm::dvec3(want.X(), want.Y(), want.Z())), 1e-9 * diag)
            << p.path << " patch " << patch;
      }
    }
    EXPECT_EQ(p.numFaces, faces);
  }
  EXPECT_EQ(face, m.numFaces);
}

TEST(CadXde, LinkagePartsNamesColoursAndPlacementsMatchXde) {
  const CadModel m = Read("linkage.step");
  ASSERT_TRUE(m.surface);
  ASSERT_EQ(m.parts.size(), 8u);  // 2 links x (pin, 2 nuts, washer)
  CheckAgainstXde(m, "linkage.step");

  // What the generator wrote (tests/tools/make_cad_assembly.cpp), as XDE reads it back.
  const glm::vec3 white(1.0f), red(1, 0, 0), green(0, 1, 0), yellow(1, 1, 0), blue(0, 0, 1);
  EXPECT_EQ(m.parts[1].path, "Linkage/Link 1/Nut instance 1");
  ExpectColor(m.parts[0].color, white, "pin (generic colour)");
  ExpectColor(m.parts[1].color, red, "nut instance 1 (instance over part)");
  ExpectColor(m.parts[2].color, green, "nut instance 2 (generic instance colour)");
  ExpectColor(m.parts[3].color, std::nullopt, "washer of link 1 (no colour anywhere)");
  ExpectColor(m.parts[7].color, yellow, "washer of link 2 (inherited from Link 2)");
  int blueFaces = 0;
  for (const CadFaceSummary& f : m.faces) blueFaces += f.color && *f.color == blue;
  EXPECT_EQ(blueFaces, 2);  // the pin's top face, once per link
  // The colour groups partition the patches.
  int patches = 0;
  for (const CadColorGroup& g : m.colorGroups) patches += g.surface->NumPatches();
  EXPECT_EQ(patches, m.surface->NumPatches());
  EXPECT_EQ(m.colorGroups.size(), 6u);  // white, blue, red, green, none, yellow
}

// IGES has no assemblies: XDE gives one part, with the colours the writer put on its faces.
TEST(CadXde, LinkageIgesColoursMatchXde) {
  const CadModel m = Read("linkage.igs");
  ASSERT_TRUE(m.surface);
  CheckAgainstXde(m, "linkage.igs");
  int red = 0;
  for (const CadFaceSummary& f : m.faces) red += f.color && *f.color == glm::vec3(1, 0, 0);
  EXPECT_GT(red, 0);
  EXPECT_EQ(m.unitScale, 1.0);  // the global section's unit flag 2: millimetres
}

TEST(CadXde, FilesWithoutColoursHaveOnePartAndNoColourGroups) {
  const CadModel m = Read("screw.step");
  ASSERT_EQ(m.parts.size(), 1u);
  EXPECT_EQ(m.parts[0].name, "the product name");  // screw.step's PRODUCT entity
  EXPECT_EQ(m.parts[0].numFaces, 10);
  EXPECT_TRUE(m.colorGroups.empty());
  const CadModel b = Read("bottle.brep");
  ASSERT_EQ(b.parts.size(), 1u);
  EXPECT_EQ(b.parts[0].name, "");
  EXPECT_EQ(b.unitScale, 1.0);
}

// The numbers in a row of the report's table that starts with `label`.
std::vector<int> Row(const std::string& report, const std::string& label) {
  std::istringstream in(report);
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream words(line);
    std::string first;
    words >> first;
    if (first != label) continue;
    std::vector<int> numbers;
    for (int n; words >> n;) numbers.push_back(n);
    return numbers;
  }
  return {};
}

TEST(CadXde, InfoCountsMatchOpenCascadesTopology) {
  const CadModel m = Read("screw.step");
  const std::string report = FormatCadInfo(m);
  // OpenCASCADE's own counts of the same file.
  Oracle xde(CadTestPart("screw.step"));
  ASSERT_EQ(xde.leaves.size(), 1u);
  std::map<std::string, std::pair<int, int>> byType;  // faces, reversed
  int edges = 0, seams = 0, degenerated = 0, wires = 0, faces = 0;
  for (TopExp_Explorer x(xde.leaves[0].part, TopAbs_FACE); x.More(); x.Next(), ++faces) {
    const TopoDS_Face f = TopoDS::Face(x.Current());
    Handle(Geom_Surface) s = BRep_Tool::Surface(f);
    while (auto t = Handle(Geom_RectangularTrimmedSurface)::DownCast(s)) s = t->BasisSurface();
    const char* type = GeomAdaptor_Surface(s).GetType() == GeomAbs_Plane      ? "plane"
                       : GeomAdaptor_Surface(s).GetType() == GeomAbs_Cylinder ? "cylinder"
                       : GeomAdaptor_Surface(s).GetType() == GeomAbs_Cone     ? "cone"
                       : GeomAdaptor_Surface(s).GetType() == GeomAbs_Torus    ? "torus"
                                                                              : "other";
    byType[type].first += 1;
    byType[type].second += f.Orientation() == TopAbs_REVERSED;
    for (TopExp_Explorer w(f, TopAbs_WIRE); w.More(); w.Next()) ++wires;
    for (TopExp_Explorer e(f, TopAbs_EDGE); e.More(); e.Next()) {
      const TopoDS_Edge edge = TopoDS::Edge(e.Current());
      ++edges;
      seams += BRep_Tool::IsClosed(edge, f);
      degenerated += BRep_Tool::Degenerated(edge);
    }
  }
  // Measured so, and held here: screw.step has 10 faces, 44 edge uses, 3 seams walked twice.
  EXPECT_EQ(faces, 10);
  EXPECT_EQ(edges, 44);
  EXPECT_EQ(seams, 6);
  for (const auto& [type, counts] : byType) {
    const std::vector<int> row = Row(report, type);
    ASSERT_GE(row.size(), 2u) << type << "\n" << report;
    EXPECT_EQ(row[0], counts.first) << type;
    EXPECT_EQ(row[1], counts.second) << type;
  }
  EXPECT_EQ(Row(report, "sphere"), (std::vector<int>{0, 0, 0, 0, 0}));
  EXPECT_EQ(Row(report, "total").at(0), faces);
  std::ostringstream loops, edgeLine;
  loops << "trimmed loops  " << wires << " outer, 0 inner";
  edgeLine << "edges          " << edges << " in loops: " << seams << " on seams";
  EXPECT_NE(report.find(loops.str()), std::string::npos) << report;
  EXPECT_NE(report.find(edgeLine.str()), std::string::npos) << report;
  EXPECT_NE(report.find(std::to_string(degenerated) + " degenerated"), std::string::npos);
  EXPECT_NE(report.find("millimetre, read in mm (x1 mm per file unit)"), std::string::npos);
  EXPECT_NE(report.find("the product name     10          1  none"), std::string::npos) << report;
}

TEST(CadXde, ColourHexIsTheSrgbEncoding) {
  EXPECT_EQ(CadColorHex(glm::vec3(1.0f, 0.0f, 0.0f)), "#ff0000");
  // 0.2122 linear is sRGB 0.498 = 127/255 (OpenCASCADE's GRAY50).
  EXPECT_EQ(CadColorHex(glm::vec3(0.212231f)), "#7f7f7f");
}

// The program renders the file's colours: seen from +y in orthographic view, Link 1's upper
// nut (red instance, z 7..9) and lower nut (green, z 1..3) at x = 0; with --material the user's
// material wins and the same pixels are grey.
TEST(CadXde, RenderUsesTheColoursUnlessAMaterialIsGiven) {
  const std::filesystem::path dir = test::FreshDir("cad_xde_render");
  auto render = [&](const std::string& extra, const std::string& name) {
    const std::string out = (dir / name).string();
    const std::string command = std::string(PATCHLIGHT_TEST_PROGRAM) + " render '" +
                                CadTestPart("linkage.step") + "' -o '" + out +
                                "' --size 192x108 --spp 1 --eye 0,50,5 --target 0,0,5 "
                                "--ortho 12 -q " +
                                extra;
    EXPECT_EQ(std::system(command.c_str()), 0) << command;
    Image image;
    std::string error;
    EXPECT_TRUE(ReadImage(out, &image, &error)) << error;
    return image;
  };
  // 108 rows for 12 units: 9 px per unit; row 54 is z = 5, column 96 is x = 0.
  const Image colored = render("", "colored.exr");
  ASSERT_EQ(colored.width, 192);
  const float* upper = colored.Pixel(96, 54 - 3 * 9);  // z = 8
  const float* lower = colored.Pixel(96, 54 + 3 * 9);  // z = 2
  // The hue: the colour's own channel dominates by far (lit red has no green or blue at all;
  // white light on it adds only the specular highlight, which is not at the centre).
  EXPECT_GT(upper[0], 4.0f * std::max(upper[1], upper[2])) << upper[0] << " " << upper[1];
  EXPECT_GT(lower[1], 4.0f * std::max(lower[0], lower[2])) << lower[0] << " " << lower[1];
  const Image plain = render("--material plastic", "plain.exr");
  const float* p = plain.Pixel(96, 54 - 3 * 9);
  // Grey plastic under the default key and fill, which are slightly tinted (measured
  // 0.434, 0.439, 0.449): no channel leads by more than 10 %.
  const float lo = std::min({p[0], p[1], p[2]}), hi = std::max({p[0], p[1], p[2]});
  EXPECT_GT(lo, 0.05f);
  EXPECT_LT(hi, 1.1f * lo) << p[0] << " " << p[1] << " " << p[2];
}

}  // namespace
}  // namespace patchlight
