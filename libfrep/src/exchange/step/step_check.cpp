// SPDX-License-Identifier: MIT
// The STEP writer's check of its own file (step_check.hpp): read back with OCCT's XDE reader as a
// receiving system would, each body found by name, valid, closed and of the written volume.
#include "step_check.hpp"

#include <BRepCheck_Analyzer.hxx>
#include <BRep_Tool.hxx>
#include <GProp_GProps.hxx>
#include <Message_ProgressRange.hxx>
#include <STEPCAFControl_Reader.hxx>
#include <TCollection_AsciiString.hxx>
#include <TDF_LabelSequence.hxx>
#include <TDataStd_Name.hxx>
#include <TDocStd_Document.hxx>
#include <TopExp_Explorer.hxx>
#include <TopoDS.hxx>
#include <Transfer_FinderProcess.hxx>
#include <Transfer_TransientProcess.hxx>
#include <XCAFApp_Application.hxx>
#include <XCAFDoc_DocumentTool.hxx>
#include <XCAFDoc_ShapeTool.hxx>
#include <XSAlgo.hxx>
#include <XSAlgo_AlgoContainer.hxx>
#include <cmath>
#include <map>
#include <mutex>
#include <optional>
#include <thread>

#include "brep_ops.hpp"
#include "mesh_bodies.hpp"

namespace frep::exchange::step {
namespace {

std::string label_name(const TDF_Label& l) {
  Handle(TDataStd_Name) n;
  if (!l.FindAttribute(TDataStd_Name::GetID(), n)) return {};
  return TCollection_AsciiString(n->Get()).ToCString();
}

// The STEP reader's shape healing (XSAlgo_AlgoContainer::ProcessShape: ShapeFix_Shape on every
// shape read) switched off while alive for shapes of planar faces only. Healing is what gives
// the other faces their 2D curves (the writer leaves them out), but planar faces need none (OCCT
// makes them on the fly), and on a mesh-based body of thousands of faces healing is most of the
// reading (ShapeFix_Shell orienting faces that are oriented already). The container is global
// and FreeCAD shares the process: the one in place is asked for everything else (another
// thread's reads included) and put back after, and two of these are never alive at once.
class HealCurvedOnly {
 public:
  HealCurvedOnly() : lock_(mutex()) {
    XSAlgo::Init();
    previous_ = XSAlgo::AlgoContainer();
    XSAlgo::SetAlgoContainer(new Container(previous_, std::this_thread::get_id()));
  }
  ~HealCurvedOnly() { XSAlgo::SetAlgoContainer(previous_); }
  HealCurvedOnly(const HealCurvedOnly&) = delete;
  HealCurvedOnly& operator=(const HealCurvedOnly&) = delete;

 private:
  class Container : public XSAlgo_AlgoContainer {
   public:
    Container(const Handle(XSAlgo_AlgoContainer) & inner, std::thread::id reader)
        : inner_(inner), reader_(reader) {
      SetToolContainer(inner->ToolContainer());
    }
    void PrepareForTransfer() const override { inner_->PrepareForTransfer(); }
    TopoDS_Shape ProcessShape(const TopoDS_Shape& shape, Standard_Real precision,
                              Standard_Real max_tolerance, Standard_CString resource,
                              Standard_CString sequence, Handle(Standard_Transient) & info,
                              const Message_ProgressRange& progress,
                              Standard_Boolean non_manifold) const override {
      if (std::this_thread::get_id() == reader_ && all_planar(shape)) return shape;
      return inner_->ProcessShape(shape, precision, max_tolerance, resource, sequence, info,
                                  progress, non_manifold);
    }
    Standard_Boolean CheckPCurve(const TopoDS_Edge& edge, const TopoDS_Face& face,
                                 Standard_Real precision, Standard_Boolean seam) const override {
      return inner_->CheckPCurve(edge, face, precision, seam);
    }
    void MergeTransferInfo(const Handle(Transfer_TransientProcess) & process,
                           const Handle(Standard_Transient) & info,
                           Standard_Integer start) const override {
      inner_->MergeTransferInfo(process, info, start);
    }
    void MergeTransferInfo(const Handle(Transfer_FinderProcess) & process,
                           const Handle(Standard_Transient) & info) const override {
      inner_->MergeTransferInfo(process, info);
    }

   private:
    Handle(XSAlgo_AlgoContainer) inner_;
    std::thread::id reader_;
  };
  static std::mutex& mutex() {
    static std::mutex m;
    return m;
  }
  std::lock_guard<std::mutex> lock_;
  Handle(XSAlgo_AlgoContainer) previous_;
};

// The parts of the STEP file `file` by product name, read as a receiving system would (XDE
// reader, names on), with the reader's shape healing on every shape or (without `heal_planar`)
// on those with other than planar faces only; false when the file does not read.
bool read_parts(const std::filesystem::path& file, bool heal_planar,
                std::map<std::string, TopoDS_Shape>& by_name) {
  std::optional<HealCurvedOnly> curved_only;
  if (!heal_planar) curved_only.emplace();
  Handle(TDocStd_Document) doc;
  XCAFApp_Application::GetApplication()->NewDocument("MDTV-XCAF", doc);
  STEPCAFControl_Reader reader;
  reader.SetNameMode(true);
  reader.SetColorMode(false);
  const bool read =
      reader.ReadFile(file.string().c_str()) == IFSelect_RetDone && reader.Transfer(doc);
  if (read) {
    Handle(XCAFDoc_ShapeTool) shapes = XCAFDoc_DocumentTool::ShapeTool(doc->Main());
    TDF_LabelSequence all;
    shapes->GetShapes(all);
    for (int k = 1; k <= all.Length(); ++k) {
      if (!shapes->IsAssembly(all.Value(k)))
        by_name.emplace(label_name(all.Value(k)), shapes->GetShape(all.Value(k)));
    }
  }
  XCAFApp_Application::GetApplication()->Close(doc);
  return read;
}

// What is wrong with `s`, read back for `body`: BRepCheck-valid, as many closed solids as
// written, the same volume within 0.5 %; empty when nothing.
std::string read_back_problem(const TopoDS_Shape& s, const BrepBody& body) {
  std::string what;
  std::size_t closed = 0;
  for (TopExp_Explorer e(s, TopAbs_SOLID); e.More(); e.Next()) {
    TopExp_Explorer shell(e.Current(), TopAbs_SHELL);
    if (shell.More() && BRep_Tool::IsClosed(shell.Current())) ++closed;
  }
  if (!BRepCheck_Analyzer(s).IsValid()) what = "invalid (BRepCheck)";
  if (count(s, TopAbs_SOLID) != body.solids || closed != body.solids) {
    what += std::string(what.empty() ? "" : ", ") + std::to_string(count(s, TopAbs_SOLID)) +
            " solid(s) (" + std::to_string(closed) + " closed) instead of " +
            std::to_string(body.solids);
  }
  const double v = properties(s, 1e-5, true).Mass();  // ample for a check to 5e-3
  if (!(std::abs(v - body.volume) <= 5e-3 * std::abs(body.volume))) {
    what += std::string(what.empty() ? "" : ", ") + "volume " + four_digits(v) +
            " mm3 instead of " + four_digits(body.volume);
  }
  return what;
}

// The bodies of `bodies` that `file` does not hold as written, with what is wrong, read back
// as read_parts() does.
std::vector<std::pair<std::size_t, std::string>> read_back_problems(
    const std::filesystem::path& file, const std::vector<const BrepBody*>& bodies,
    bool heal_planar) {
  std::map<std::string, TopoDS_Shape> by_name;
  if (!read_parts(file, heal_planar, by_name)) return {{0, "the file does not read back"}};
  std::vector<std::pair<std::size_t, std::string>> problems;
  for (std::size_t i = 0; i < bodies.size(); ++i) {
    const auto it = by_name.find(bodies[i]->name);
    const std::string what =
        it == by_name.end() ? "not found by its name" : read_back_problem(it->second, *bodies[i]);
    if (!what.empty())
      problems.emplace_back(i, "body '" + bodies[i]->name + "' reads back " + what);
  }
  return problems;
}

}  // namespace

std::vector<std::pair<std::size_t, std::string>> verify_step(
    const std::filesystem::path& file, const std::vector<const BrepBody*>& bodies,
    StepReadBack how) {
  if (how != StepReadBack::Healed) {
    auto problems = read_back_problems(file, bodies, false);
    if (problems.empty() || how == StepReadBack::PlanarUnhealed) return problems;
  }
  return read_back_problems(file, bodies, true);
}

}  // namespace frep::exchange::step
