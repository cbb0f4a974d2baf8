// Writes tests/data/cad/linkage.step and linkage.igs: a small assembly with names, colours and
// placements at every level XDE knows, built after OpenCASCADE's own sample
// (samples/tcl/xde.tcl: a pin and two instances of one nut, named, coloured per part and per
// instance), nested one level deeper. Usage: make_cad_assembly OUTPUT_FOLDER.
//
//   Linkage (assembly)
//     Link 1 -> Link, at the origin
//     Link 2 -> Link, rotated 90 deg about x and moved by (8, 0, 0); instance colour yellow
//   Link (assembly)
//     Pin instance    -> Pin (cylinder r 1, h 10): generic colour white, its top face blue
//     Nut instance 1  -> Nut (cylinder r 2, h 2) at z 7: instance colour red
//     Nut instance 2  -> Nut at z 1: instance colour green (generic)
//     Washer instance -> Washer (cylinder r 1.5, h 0.5) at z 4.5: no colour of its own
//   Nut: surface colour grey (GRAY50)
#include <BRepPrimAPI_MakeCylinder.hxx>
#include <IGESCAFControl_Writer.hxx>
#include <Quantity_Color.hxx>
#include <STEPCAFControl_Writer.hxx>
#include <STEPControl_StepModelType.hxx>
#include <TDataStd_Name.hxx>
#include <TDocStd_Document.hxx>
#include <TopExp_Explorer.hxx>
#include <TopoDS.hxx>
#include <XCAFApp_Application.hxx>
#include <XCAFDoc_ColorTool.hxx>
#include <XCAFDoc_DocumentTool.hxx>
#include <XCAFDoc_ShapeTool.hxx>
#include <gp_Trsf.hxx>

#include <BRep_Tool.hxx>
#include <Geom_Plane.hxx>

#include <cstdio>
#include <string>

namespace {

void SetName(const TDF_Label& l, const char* name) {
  TDataStd_Name::Set(l, TCollection_ExtendedString(name));
}

TopLoc_Location Moved(double x, double y, double z) {
  gp_Trsf t;
  t.SetTranslation(gp_Vec(x, y, z));
  return TopLoc_Location(t);
}

// The pin's top face: the plane face at z = 10.
TopoDS_Shape TopFace(const TopoDS_Shape& pin) {
  for (TopExp_Explorer x(pin, TopAbs_FACE); x.More(); x.Next()) {
    const TopoDS_Face f = TopoDS::Face(x.Current());
    if (Handle(Geom_Plane) p = Handle(Geom_Plane)::DownCast(BRep_Tool::Surface(f)))
      if (p->Location().Z() > 5.0) return f;
  }
  return TopoDS_Shape();
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: make_cad_assembly OUTPUT_FOLDER\n");
    return 2;
  }
  const std::string dir = argv[1];
  Handle(XCAFApp_Application) app = XCAFApp_Application::GetApplication();
  Handle(TDocStd_Document) doc;
  app->NewDocument("MDTV-XCAF", doc);
  Handle(XCAFDoc_ShapeTool) shapes = XCAFDoc_DocumentTool::ShapeTool(doc->Main());
  Handle(XCAFDoc_ColorTool) colors = XCAFDoc_DocumentTool::ColorTool(doc->Main());

  const TopoDS_Shape pinShape = BRepPrimAPI_MakeCylinder(1.0, 10.0).Shape();
  const TDF_Label pin = shapes->AddShape(pinShape, false);
  const TDF_Label nut = shapes->AddShape(BRepPrimAPI_MakeCylinder(2.0, 2.0).Shape(), false);
  const TDF_Label washer = shapes->AddShape(BRepPrimAPI_MakeCylinder(1.5, 0.5).Shape(), false);
  SetName(pin, "Pin");
  SetName(nut, "Nut");
  SetName(washer, "Washer");
  colors->SetColor(pin, Quantity_Color(Quantity_NOC_WHITE), XCAFDoc_ColorGen);
  colors->SetColor(shapes->AddSubShape(pin, TopFace(pinShape)), Quantity_Color(Quantity_NOC_BLUE1),
                   XCAFDoc_ColorSurf);
  colors->SetColor(nut, Quantity_Color(Quantity_NOC_GRAY50), XCAFDoc_ColorSurf);

  const TDF_Label link = shapes->NewShape();
  SetName(link, "Link");
  SetName(shapes->AddComponent(link, pin, TopLoc_Location()), "Pin instance");
  const TDF_Label nut1 = shapes->AddComponent(link, nut, Moved(0, 0, 7));
  const TDF_Label nut2 = shapes->AddComponent(link, nut, Moved(0, 0, 1));
  SetName(nut1, "Nut instance 1");
  SetName(nut2, "Nut instance 2");
  SetName(shapes->AddComponent(link, washer, Moved(0, 0, 4.5)), "Washer instance");
  colors->SetColor(nut1, Quantity_Color(Quantity_NOC_RED), XCAFDoc_ColorSurf);
  colors->SetColor(nut2, Quantity_Color(Quantity_NOC_GREEN), XCAFDoc_ColorGen);

  const TDF_Label linkage = shapes->NewShape();
  SetName(linkage, "Linkage");
  SetName(shapes->AddComponent(linkage, link, TopLoc_Location()), "Link 1");
  gp_Trsf turn;
  turn.SetRotation(gp_Ax1(gp_Pnt(0, 0, 0), gp_Dir(1, 0, 0)), M_PI / 2);
  gp_Trsf move;
  move.SetTranslation(gp_Vec(8, 0, 0));
  const TDF_Label link2 = shapes->AddComponent(linkage, link, TopLoc_Location(move * turn));
  SetName(link2, "Link 2");
  colors->SetColor(link2, Quantity_Color(Quantity_NOC_YELLOW), XCAFDoc_ColorSurf);
  shapes->UpdateAssemblies();

  STEPCAFControl_Writer step;
  step.SetColorMode(true);
  step.SetNameMode(true);
  if (!step.Perform(doc, (dir + "/linkage.step").c_str())) {
    std::fprintf(stderr, "make_cad_assembly: writing the STEP file failed\n");
    return 1;
  }
  IGESCAFControl_Writer iges;
  iges.SetColorMode(true);
  iges.SetNameMode(true);
  if (!iges.Perform(doc, (dir + "/linkage.igs").c_str())) {
    std::fprintf(stderr, "make_cad_assembly: writing the IGES file failed\n");
    return 1;
  }
  app->Close(doc);
  return 0;
}
