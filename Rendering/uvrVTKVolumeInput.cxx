#include "uvrVTKVolumeInput.h"

#include "uvrTransferFunction.h"
#include "uvrVTKScalars.h"

#include "vtkCellData.h"
#include "vtkCellType.h"
#include "vtkCrackFreeTetrahedralize.h"
#include "vtkDataArray.h"
#include "vtkDataSet.h"
#include "vtkIdList.h"
#include "vtkIdTypeArray.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkSMPThreadLocal.h"
#include "vtkSMPTools.h"
#include "vtkTimerLog.h"
#include "vtkUnstructuredGrid.h"

#include <algorithm>
#include <cmath>

namespace uvr
{
namespace
{
bool AllTetrahedra(vtkDataSet* data)
{
  auto* grid = vtkUnstructuredGrid::SafeDownCast(data);
  if (grid)
  {
    return grid->IsHomogeneous() && grid->GetCellType(0) == VTK_TETRA;
  }
  for (vtkIdType c = 0; c < data->GetNumberOfCells(); ++c)
  {
    if (data->GetCellType(c) != VTK_TETRA)
    {
      return false;
    }
  }
  return true;
}

// A time step on a split mesh: the split's point data becomes the input's (its points are the
// input's, in order), its cell data the input's through vtkOriginalCellIds. False when the split
// added points (their values come from the split's own interpolation): split again then.
bool PassAttributes(vtkDataSet* input, vtkUnstructuredGrid* split)
{
  auto* original =
    vtkIdTypeArray::SafeDownCast(split->GetCellData()->GetArray("vtkOriginalCellIds"));
  if (!original || split->GetNumberOfPoints() != input->GetNumberOfPoints())
  {
    return false;
  }
  split->GetPointData()->ShallowCopy(input->GetPointData());
  const vtkIdType tets = split->GetNumberOfCells();
  vtkNew<vtkIdList> from, to;
  from->SetNumberOfIds(tets);
  to->SetNumberOfIds(tets);
  for (vtkIdType t = 0; t < tets; ++t)
  {
    from->SetId(t, original->GetValue(t));
    to->SetId(t, t);
  }
  vtkNew<vtkCellData> cells;
  cells->CopyAllocate(input->GetCellData(), tets);
  cells->CopyData(input->GetCellData(), from, to);
  cells->AddArray(original);
  split->GetCellData()->ShallowCopy(cells);
  return true;
}

// Whether the attenuation is positive anywhere on [lo, hi]: at lo, at hi, or at a node in
// between (tau is linear between nodes). nonZeroBefore[i] counts the nodes j < i with tau > 0.
bool HasOpacity(
  const TransferFunction& tf, const std::vector<int>& nonZeroBefore, double lo, double hi)
{
  const std::ptrdiff_t k0 = tf.FindInterval(lo);
  const std::ptrdiff_t k1 = tf.FindInterval(hi);
  if (tf.EvaluateInInterval(k0, lo).Tau > 0.0 || tf.EvaluateInInterval(k1, hi).Tau > 0.0)
  {
    return true;
  }
  return nonZeroBefore[k1 + 1] - nonZeroBefore[k0 + 1] > 0;
}

// The scalar range of tet t (one value for cell scalars); false when a value is NaN or infinite
// (divergence, masked cells), which makes the tet transparent on every backend.
bool TetScalarRange(const std::int64_t* tets, const double* scalars, bool cellScalars, vtkIdType t,
  double& lo, double& hi)
{
  if (cellScalars)
  {
    lo = hi = scalars[t];
    return std::isfinite(lo);
  }
  const std::int64_t* ids = tets + 4 * t;
  lo = hi = scalars[ids[0]];
  bool finite = std::isfinite(lo);
  for (int k = 1; k < 4; ++k)
  {
    const double s = scalars[ids[k]];
    lo = std::min(lo, s);
    hi = std::max(hi, s);
    finite = finite && std::isfinite(s);
  }
  return finite;
}

// Per tet: visible (1) or not (0: a non-finite scalar, or zero attenuation over its scalar range).
struct ClassifyTets
{
  const std::int64_t* Tets;
  const double* Scalars;
  bool CellScalars;
  const TransferFunction* TF;
  const std::vector<int>* NonZeroBefore;
  unsigned char* Visible;
  void operator()(vtkIdType begin, vtkIdType end)
  {
    for (vtkIdType t = begin; t < end; ++t)
    {
      double lo, hi;
      const bool finite = TetScalarRange(this->Tets, this->Scalars, this->CellScalars, t, lo, hi);
      this->Visible[t] = finite && HasOpacity(*this->TF, *this->NonZeroBefore, lo, hi);
    }
  }
};
}

VTKVolumeInput::VTKVolumeInput() = default;
VTKVolumeInput::~VTKVolumeInput() = default;

bool VTKVolumeInput::UpdateMesh(vtkDataSet* input, bool splitNonTetrahedra)
{
  this->Error.clear();
  this->Warnings.clear();
  this->SplitReport.clear();
  this->SplitSeconds = 0.0;
  vtkDataSet* tetrahedra = input;
  if (splitNonTetrahedra && input->GetNumberOfCells() > 0 && !AllTetrahedra(input))
  {
    // Hexahedra, wedges, polyhedra...: split crack-free once, and again only when the cells or
    // the points change; a time step (new point or cell data on the same cells) keeps the split
    // and hands it the new data.
    const vtkMTimeType whole = input->GetMTime();
    const bool sameCells = this->Split && this->SplitGeometry.Same(input);
    if (!sameCells || (this->SplitTime != whole && !PassAttributes(input, this->Split)))
    {
      vtkNew<vtkTimerLog> timer;
      timer->StartTimer();
      vtkNew<vtkCrackFreeTetrahedralize> split;
      split->SetInputData(input);
      split->Update();
      this->Split = split->GetOutput();
      this->SplitReport = split->GetReport();
      timer->StopTimer();
      this->SplitSeconds = timer->GetElapsedTime();
    }
    this->SplitGeometry.Take(input); // equal contents: the next frame compares by identity
    this->SplitTime = whole;
    tetrahedra = this->Split;
  }
  if (!this->Mesh.Update(tetrahedra))
  {
    this->Tetrahedra = nullptr;
    this->Error = this->Mesh.Error();
    return false;
  }
  this->Tetrahedra = tetrahedra;
  if (this->Mesh.WasRebuilt())
  {
    ++this->MeshVersion;
    this->ScalarArray = nullptr; // the scalars are the new mesh's to convert
    this->Warnings = this->Mesh.Warnings();
  }
  return true;
}

bool VTKVolumeInput::UpdateScalars(vtkDataArray* scalars, bool cellScalars, int component)
{
  this->Error.clear();
  if (this->ScalarArray == scalars && this->ScalarTime == scalars->GetMTime() &&
    this->ScalarComponent == component && this->CellScalars == cellScalars)
  {
    return true;
  }
  const TetMeshView mesh = this->Mesh.View();
  const vtkIdType n = cellScalars ? static_cast<vtkIdType>(mesh.NumberOfTets)
                                  : static_cast<vtkIdType>(mesh.NumberOfPoints);
  if (scalars->GetNumberOfTuples() < n)
  {
    this->Error = "The scalar array has " + std::to_string(scalars->GetNumberOfTuples()) +
      " tuples for " + std::to_string(n) + (cellScalars ? " cells." : " points.");
    return false;
  }
  ConvertScalars(scalars, n, component, this->Scalars);
  FiniteScalarRange(scalars, component, this->ScalarRange);
  this->ScalarArray = scalars;
  this->ScalarTime = scalars->GetMTime();
  this->ScalarComponent = component;
  this->CellScalars = cellScalars;
  ++this->ScalarsVersion;
  return true;
}

std::size_t VTKVolumeInput::GetMemorySize() const
{
  return this->Mesh.GetMemorySize() +
    (this->Split ? static_cast<std::size_t>(this->Split->GetActualMemorySize()) * 1024 : 0) +
    this->Scalars.capacity() * sizeof(double) + this->Visibility.capacity();
}

vtkIdType VTKVolumeInput::GetNumberOfFiniteTets()
{
  if (this->FiniteTetsScalars != this->ScalarsVersion)
  {
    const TetMeshView mesh = this->Mesh.View();
    vtkSMPThreadLocal<vtkIdType> counts(0); // the exemplar: a thread's count starts at 0
    vtkSMPTools::For(0, static_cast<vtkIdType>(mesh.NumberOfTets), 16384,
      [&](vtkIdType begin, vtkIdType end)
      {
        vtkIdType& count = counts.Local();
        double lo, hi;
        for (vtkIdType t = begin; t < end; ++t)
        {
          count += TetScalarRange(mesh.Tets, this->Scalars.data(), this->CellScalars, t, lo, hi);
        }
      });
    this->FiniteTets = 0;
    for (vtkIdType count : counts)
    {
      this->FiniteTets += count;
    }
    this->FiniteTetsScalars = this->ScalarsVersion;
  }
  return this->FiniteTets;
}

const std::vector<unsigned char>& VTKVolumeInput::GetVisibility(const TransferFunction& tf)
{
  // Only the attenuation decides whether a tet contributes (emission is colour x attenuation).
  std::vector<double> key;
  key.reserve(2 * tf.GetNumberOfNodes());
  for (std::size_t i = 0; i < tf.GetNumberOfNodes(); ++i)
  {
    key.push_back(tf.GetNodeScalar(i));
    key.push_back(tf.GetNodeValue(i).Tau);
  }
  const TetMeshView mesh = this->Mesh.View();
  if (this->VisibilityScalars == this->ScalarsVersion && key == this->VisibilityKey &&
    this->Visibility.size() == static_cast<std::size_t>(mesh.NumberOfTets))
  {
    return this->Visibility;
  }
  std::vector<int> nonZeroBefore(tf.GetNumberOfNodes() + 1, 0);
  for (std::size_t i = 0; i < tf.GetNumberOfNodes(); ++i)
  {
    nonZeroBefore[i + 1] = nonZeroBefore[i] + (tf.GetNodeValue(i).Tau > 0.0 ? 1 : 0);
  }
  this->Visibility.resize(static_cast<std::size_t>(mesh.NumberOfTets));
  ClassifyTets classify{ mesh.Tets, this->Scalars.data(), this->CellScalars, &tf, &nonZeroBefore,
    this->Visibility.data() };
  vtkSMPTools::For(0, static_cast<vtkIdType>(mesh.NumberOfTets), 16384, classify);
  this->VisibilityKey = key;
  this->VisibilityScalars = this->ScalarsVersion;
  return this->Visibility;
}
}
