// STEP and IGES through XDE: the document's assembly tree walked to its leaves, each leaf a
// placed part occurrence with its name, instance path and colours (surfaces/cad/cad_xde.h).
#include "surfaces/cad/cad_xde.h"

#include <BRep_Builder.hxx>
#include <IFSelect_ReturnStatus.hxx>
#include <IGESCAFControl_Reader.hxx>
#include <IGESData_GlobalSection.hxx>
#include <IGESData_IGESModel.hxx>
#include <NCollection_DataMap.hxx>
#include <Quantity_Color.hxx>
#include <STEPCAFControl_Reader.hxx>
#include <STEPControl_Reader.hxx>
#include <TColStd_SequenceOfAsciiString.hxx>
#include <TCollection_AsciiString.hxx>
#include <TDF_Label.hxx>
#include <TDF_LabelSequence.hxx>
#include <TDF_Tool.hxx>
#include <TDataStd_Name.hxx>
#include <TDocStd_Document.hxx>
#include <TopExp_Explorer.hxx>
#include <TopTools_ShapeMapHasher.hxx>
#include <TopoDS.hxx>
#include <TopoDS_Compound.hxx>
#include <XCAFApp_Application.hxx>
#include <XCAFDoc_ColorTool.hxx>
#include <XCAFDoc_DocumentTool.hxx>
#include <XCAFDoc_ShapeTool.hxx>
#include <XCAFPrs_DocumentExplorer.hxx>
#include <XCAFPrs_Style.hxx>

#include <algorithm>
#include <cctype>
#include <map>

namespace patchlight::cad {
namespace {

// OpenCASCADE 7.5 and later keep Quantity_Color in linear RGB (Quantity_TOC_RGB is linear,
// Quantity_TOC_sRGB the gamma-encoded form), and 7.6's STEP reader takes a file's COLOUR_RGB
// values as sRGB and converts them (measured: COLOUR_RGB 0.498 reads as 0.2122, the sRGB
// decoding of 0.498; its writer encodes the other way). Linear RGB is what patchlight's
// materials hold, so the values pass unchanged.
glm::vec3 Linear(const Quantity_Color& c) {
  double r = 0.0, g = 0.0, b = 0.0;
  c.Values(r, g, b, Quantity_TOC_RGB);
  return glm::vec3(float(r), float(g), float(b));
}

// A label's own colour: surface before generic (curve colours do not colour faces).
std::optional<glm::vec3> LabelColor(const Handle(XCAFDoc_ColorTool) & tool, const TDF_Label& l) {
  Quantity_Color c;
  if (tool->GetColor(l, XCAFDoc_ColorSurf, c) || tool->GetColor(l, XCAFDoc_ColorGen, c))
    return Linear(c);
  return std::nullopt;
}

std::string Name(const TDF_Label& l) {
  Handle(TDataStd_Name) name;
  if (l.IsNull() || !l.FindAttribute(TDataStd_Name::GetID(), name)) return "";
  // Non-ASCII characters become UTF-8 (replacement character 0).
  return TCollection_AsciiString(name->Get()).ToCString();
}

std::string Lowercase(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  return s;
}

// Millimetres per unit for the length units STEP names (OpenCASCADE converts to mm on reading).
double MillimetresPer(const std::string& unit) {
  static const std::map<std::string, double> units = {
      {"millimetre", 1.0},  {"millimeter", 1.0},  {"mm", 1.0},        {"centimetre", 10.0},
      {"centimeter", 10.0}, {"metre", 1000.0},    {"meter", 1000.0},  {"m", 1000.0},
      {"inch", 25.4},       {"in", 25.4},         {"foot", 304.8},    {"ft", 304.8},
      {"micrometre", 1e-3}, {"micrometer", 1e-3}, {"kilometre", 1e6}, {"kilometer", 1e6}};
  auto it = units.find(unit);
  return it == units.end() ? 0.0 : it->second;
}

// The file's length unit(s), comma-separated and without repeats.
std::string JoinUnits(const TColStd_SequenceOfAsciiString& names) {
  std::string s;
  for (int i = 1; i <= names.Length(); ++i) {
    const std::string n = Lowercase(names(i).ToCString());
    if (s.find(n) == std::string::npos) s += (s.empty() ? "" : ", ") + n;
  }
  return s;
}

// The XDE document, closed when the read is over (the application keeps its documents).
struct Document {
  Handle(XCAFApp_Application) app = XCAFApp_Application::GetApplication();
  Handle(TDocStd_Document) doc;
  Document() { app->NewDocument("MDTV-XCAF", doc); }
  ~Document() {
    if (!doc.IsNull() && doc->IsOpened()) app->Close(doc);
  }
  Document(const Document&) = delete;
  Document& operator=(const Document&) = delete;
};

// Reads and transfers the file into doc; the messages match the plain readers' of before.
template <typename Reader>
bool Transfer(Reader& reader, const std::string& path, const char* format,
              Handle(TDocStd_Document) & doc, std::string& error) {
  reader.SetColorMode(true);
  reader.SetNameMode(true);
  reader.SetLayerMode(false);
  const IFSelect_ReturnStatus status = reader.ReadFile(path.c_str());
  if (status != IFSelect_RetDone) {
    error = std::string("not a readable ") + format + " file (" +
            (status == IFSelect_RetVoid ? "no data" : "syntax or structure errors") + ")";
    return false;
  }
  if (reader.NbRootsForTransfer() == 0) {
    error = std::string("the ") + format + " file holds no shapes to transfer";
    return false;
  }
  if (!reader.Transfer(doc)) {
    error = std::string("the ") + format + " transfer produced no shape";
    return false;
  }
  return true;
}

// The colours of a part's sub-shapes per face of the part (as stored, without the occurrence's
// location): faces' own first, then shells, solids and compounds for the faces still without
// one (TopAbs_FACE > SHELL > SOLID > COMPSOLID > COMPOUND in TopAbs_ShapeEnum).
using FaceColors = NCollection_DataMap<TopoDS_Shape, glm::vec3, TopTools_ShapeMapHasher>;
FaceColors SubShapeColors(const Handle(XCAFDoc_ColorTool) & tool, const TDF_Label& part) {
  TDF_LabelSequence subs;
  XCAFDoc_ShapeTool::GetSubShapes(part, subs);
  std::vector<std::pair<TopoDS_Shape, glm::vec3>> colored;
  for (TDF_LabelSequence::Iterator s(subs); s.More(); s.Next())
    if (std::optional<glm::vec3> c = LabelColor(tool, s.Value()))
      colored.emplace_back(XCAFDoc_ShapeTool::GetShape(s.Value()), *c);
  std::stable_sort(colored.begin(), colored.end(), [](const auto& a, const auto& b) {
    return a.first.ShapeType() > b.first.ShapeType();
  });
  FaceColors faces;
  for (const auto& [shape, color] : colored)
    for (TopExp_Explorer f(shape, TopAbs_FACE); f.More(); f.Next())
      if (!faces.IsBound(f.Current())) faces.Bind(f.Current(), color);
  return faces;
}

// The instance path of the explorer's current leaf: one name per level from the root.
std::string InstancePath(const XCAFPrs_DocumentExplorer& x) {
  std::string path;
  for (int depth = 0; depth <= x.CurrentDepth(); ++depth) {
    const XCAFPrs_DocumentNode& node = x.Current(depth);
    std::string name = Name(node.Label);
    if (name.empty()) name = Name(node.RefLabel);
    if (name.empty()) name = std::to_string(node.Label.Tag()).insert(0, 1, '#');
    if (!path.empty()) path += '/';
    path += name;
  }
  return path;
}

}  // namespace

bool ReadXdeFile(const std::string& path, bool step, CadModelData& out,
                 std::vector<ModelFace>& faces, TopoDS_Shape& shape, std::string& error) {
  Document d;
  if (step) {
    out.format = "STEP";
    STEPCAFControl_Reader reader;
    if (!Transfer(reader, path, "STEP", d.doc, error)) return false;
    TColStd_SequenceOfAsciiString lengths, angles, solid;
    reader.ChangeReader().FileUnits(lengths, angles, solid);
    out.fileUnits = JoinUnits(lengths);
    out.unitScale = lengths.Length() == 1 ? MillimetresPer(out.fileUnits) : 0.0;
  } else {
    out.format = "IGES";
    IGESCAFControl_Reader reader;
    if (!Transfer(reader, path, "IGES", d.doc, error)) return false;
    const IGESData_GlobalSection& global = reader.IGESModel()->GlobalSection();
    if (!global.UnitName().IsNull()) out.fileUnits = Lowercase(global.UnitName()->ToCString());
    // The global section's unit flag (IGES 5.3, §2.2.4.3 field 14); 3 names the unit instead.
    static const double kMillimetresPerFlag[] = {0.0, 25.4, 1.0,    0.0,  304.8, 1609344.0,
                                                 1e3, 1e6,  0.0254, 1e-3, 10.0,  2.54e-5};
    const int flag = global.UnitFlag();
    out.unitScale = flag == 3               ? MillimetresPer(out.fileUnits)
                    : flag > 0 && flag < 12 ? kMillimetresPerFlag[flag]
                                            : 0.0;
  }

  const Handle(XCAFDoc_ColorTool) colors = XCAFDoc_DocumentTool::ColorTool(d.doc->Main());
  std::map<std::string, int> prototypes;  // by the part label's entry
  std::map<int, FaceColors> subColors;    // by prototype
  BRep_Builder builder;
  TopoDS_Compound all;
  builder.MakeCompound(all);
  for (XCAFPrs_DocumentExplorer x(d.doc, XCAFPrs_DocumentExplorerFlags_OnlyLeafNodes); x.More();
       x.Next()) {
    const XCAFPrs_DocumentNode& node = x.Current();
    TopoDS_Shape part;
    if (!XCAFDoc_ShapeTool::GetShape(node.RefLabel, part) || part.IsNull()) continue;
    TCollection_AsciiString entry;
    TDF_Tool::Entry(node.RefLabel, entry);
    const auto [it, isNew] = prototypes.emplace(entry.ToCString(), int(prototypes.size()));
    if (isNew) subColors.emplace(it->second, SubShapeColors(colors, node.RefLabel));
    const FaceColors& faceColors = subColors.at(it->second);

    CadPart p;
    p.name = Name(node.RefLabel);
    p.path = InstancePath(x);
    p.prototype = it->second;
    if (node.Style.IsSetColorSurf()) p.color = Linear(node.Style.GetColorSurf());
    // The occurrence's placement replaces the part's own location, as in OpenCASCADE's mesh
    // writers (RWMesh_FaceIterator): node.Location already holds every level's.
    TopoDS_Shape placed = part;
    placed.Location(node.Location);
    builder.Add(all, placed);
    const int index = int(out.parts.size());
    TopExp_Explorer stored(part, TopAbs_FACE);
    for (TopExp_Explorer f(placed, TopAbs_FACE); f.More() && stored.More();
         f.Next(), stored.Next()) {
      ModelFace face;
      face.face = TopoDS::Face(f.Current());
      face.part = index;
      face.color = p.color;
      if (const glm::vec3* c = faceColors.Seek(stored.Current())) face.color = *c;
      faces.push_back(std::move(face));
      ++p.numFaces;
    }
    out.parts.push_back(std::move(p));
  }
  if (out.parts.empty()) {
    error = std::string("the ") + out.format + " transfer produced no shape";
    return false;
  }
  shape = all;
  return true;
}

}  // namespace patchlight::cad
