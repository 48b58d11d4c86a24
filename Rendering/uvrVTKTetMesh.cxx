#include "uvrVTKTetMesh.h"

#include "vtkCellArray.h"
#include "vtkCellArrayIterator.h"
#include "vtkCellType.h"
#include "vtkCamera.h"
#include "vtkCellTypes.h"
#include "vtkDataSet.h"
#include "vtkIdList.h"
#include "vtkMatrix4x4.h"
#include "vtkNew.h"
#include "vtkPoints.h"
#include "vtkSMPThreadLocal.h"
#include "vtkSMPTools.h"
#include "vtkTimerLog.h"
#include "vtkUnsignedCharArray.h"
#include "vtkUnstructuredGrid.h"

#include <algorithm>
#include <sstream>
#include <stdexcept>

namespace uvr
{
namespace
{
vtkMTimeType ModificationTime(vtkDataSet* data)
{
  // MTimes are global and increasing, so a new object at a freed address has a newer time.
  // A grid's own GetMTime includes its point and cell data: new scalars (a time step) would
  // rebuild the adjacency. Its geometry is its own time (SetPoints, SetCells, Modified), its
  // points' and its connectivity's; other data sets keep the whole GetMTime.
  auto* grid = vtkUnstructuredGrid::SafeDownCast(data);
  vtkMTimeType time = grid ? grid->vtkDataObject::GetMTime() : data->GetMTime();
  if (grid)
  {
    if (grid->GetPoints())
    {
      time = std::max(time, grid->GetPoints()->GetMTime());
    }
    if (grid->GetCells())
    {
      time = std::max(time, grid->GetCells()->GetMTime());
    }
    if (grid->GetCellTypesArray())
    {
      time = std::max(time, grid->GetCellTypesArray()->GetMTime());
    }
  }
  return time;
}

std::string NotATetrahedron(vtkIdType cell, int type)
{
  const char* name = vtkCellTypes::GetClassNameFromTypeId(type);
  std::ostringstream message;
  message << "Cell " << cell << " is a " << (name ? name : "cell of unknown type") << " (type " << type
          << "), not a tetrahedron: split the mesh into tetrahedra first (vtkCrackFreeTetrahedralize).";
  return message.str();
}

// The cell states from the view over tet ranges, counting the faces seen edge-on per thread.
struct CellStateTests
{
  const FaceAdjacency* Adjacency;
  const double* ViewPoint;
  bool Parallel;
  std::uint8_t* FaceOrder;
  MPVOSort::CellState* States;
  vtkSMPThreadLocal<vtkIdType> EdgeOn;

  void Initialize() { this->EdgeOn.Local() = 0; }
  void operator()(vtkIdType begin, vtkIdType end)
  {
    this->EdgeOn.Local() += MPVOSort::ComputeCellStatesForView(
      *this->Adjacency, this->ViewPoint, this->Parallel, begin, end, this->FaceOrder, this->States);
  }
  void Reduce() {}
};
}

void VTKTetMesh::Clear()
{
  this->Data = nullptr;
  this->Time = 0;
  this->PointCoordinates.clear();
  this->Tets.clear();
}

TetMeshView VTKTetMesh::View() const
{
  return TetMeshView{ this->PointCoordinates.data(), static_cast<std::int64_t>(this->PointCoordinates.size() / 3),
    this->Tets.data(), static_cast<std::int64_t>(this->Tets.size() / 4) };
}

bool VTKTetMesh::Update(vtkDataSet* data)
{
  this->Rebuilt = false;
  this->BuildTime = 0.0;
  if (!data)
  {
    this->Message = "No input.";
    return false;
  }
  const vtkMTimeType time = ModificationTime(data);
  if (this->Data == data && this->Time == time)
  {
    return true;
  }
  this->Clear();
  const vtkIdType cells = data->GetNumberOfCells();
  this->Tets.resize(4 * static_cast<std::size_t>(cells));
  auto* grid = vtkUnstructuredGrid::SafeDownCast(data);
  if (grid && grid->GetCells())
  {
    // Walk the connectivity directly: no virtual call per cell.
    auto iterator = vtk::TakeSmartPointer(grid->GetCells()->NewIterator());
    vtkIdType c = 0;
    for (iterator->GoToFirstCell(); !iterator->IsDoneWithTraversal(); iterator->GoToNextCell(), ++c)
    {
      vtkIdType npts;
      const vtkIdType* ids;
      iterator->GetCurrentCell(npts, ids);
      if (grid->GetCellType(c) != VTK_TETRA || npts != 4)
      {
        this->Message = NotATetrahedron(c, grid->GetCellType(c));
        this->Clear();
        return false;
      }
      std::copy(ids, ids + 4, this->Tets.begin() + 4 * c);
    }
  }
  else
  {
    vtkNew<vtkIdList> ids;
    for (vtkIdType c = 0; c < cells; ++c)
    {
      data->GetCellPoints(c, ids);
      if (data->GetCellType(c) != VTK_TETRA || ids->GetNumberOfIds() != 4)
      {
        this->Message = NotATetrahedron(c, data->GetCellType(c));
        this->Clear();
        return false;
      }
      std::copy(ids->begin(), ids->end(), this->Tets.begin() + 4 * c);
    }
  }
  const vtkIdType npoints = data->GetNumberOfPoints();
  this->PointCoordinates.resize(3 * static_cast<std::size_t>(npoints));
  for (vtkIdType p = 0; p < npoints; ++p)
  {
    data->GetPoint(p, this->PointCoordinates.data() + 3 * p);
  }
  const double start = vtkTimerLog::GetUniversalTime();
  try
  {
    this->Faces.Build(this->View());
  }
  catch (const std::exception& error)
  {
    this->Message = std::string("Cannot build the face adjacency: ") + error.what();
    this->Clear();
    return false;
  }
  this->BuildTime = vtkTimerLog::GetUniversalTime() - start;
  this->Data = data;
  this->Time = time;
  this->Rebuilt = true;
  this->Message.clear();
  return true;
}

std::size_t VTKTetMesh::GetAdjacencyMemorySize() const
{
  const FaceAdjacency& adj = this->Faces;
  return adj.Neighbors().size() * sizeof(std::int64_t) + adj.Neighbors32().size() * sizeof(std::int32_t) +
    adj.TetFaceToInteriorFace().size() * sizeof(std::int32_t) +
    adj.InteriorFaceCells().size() * sizeof(std::int64_t) +
    adj.InteriorFacePlanes().size() * sizeof(FacePlane) + adj.InteriorFaceErrorExponents().size() +
    adj.BoundaryTetFaces().size() * sizeof(std::int64_t) +
    adj.TetStatuses().size();
}

std::string VTKTetMesh::Warnings() const
{
  std::ostringstream text;
  if (this->Faces.GetNumberOfNonManifoldFaces() > 0)
  {
    text << this->Faces.GetNumberOfNonManifoldFaces()
         << " faces are used by more than two tets (non-manifold); they are treated as boundary. ";
  }
  if (this->Faces.GetNumberOfUnjoinedDuplicateFaces() > 0)
  {
    text << this->Faces.GetNumberOfUnjoinedDuplicateFaces()
         << " boundary faces coincide with more than one other (duplicate, unmerged points on a "
            "non-manifold triangle): the mesh is cracked there. Merge its points (vtkCrackFreeTetrahedralize "
            "with MergePoints on).";
  }
  return text.str();
}

vtkIdType SortBackToFront(const VTKTetMesh& mesh, MPVOSort& sort, const SampleView& view, std::vector<std::int64_t>& order)
{
  const FaceAdjacency& adjacency = mesh.Adjacency();
  const TetMeshView tets = mesh.View();
  if (adjacency.GetNumberOfTets() != tets.NumberOfTets)
  {
    throw std::invalid_argument("uvr::SortBackToFront: the face adjacency was built for another mesh");
  }
  MPVOSort::CellState* states = sort.CellStates(tets.NumberOfTets);
  CellStateTests tests{ &adjacency, view.ViewPoint, view.Parallel, sort.FaceOrderScratch(adjacency), states, {} };
  // Large grains: a tet's face tests are a few flops, so small meshes stay on one thread.
  vtkSMPTools::For(0, tets.NumberOfTets, 1 << 15, tests);
  vtkIdType edgeOn = 0;
  for (vtkIdType count : tests.EdgeOn)
  {
    edgeOn += count;
  }
  std::vector<CellRelation>& relations = sort.ExtraRelations();
  relations.clear();
  if (sort.GetMode() == MPVOSort::ImageSpaceExact)
  {
    BoundaryFaceRaster& raster = sort.Raster();
    raster.Prepare(tets, adjacency, view);
    vtkSMPThreadLocal<BoundaryFaceRaster::Scratch> scratch;
    vtkSMPThreadLocal<std::vector<CellRelation>> found;
    const BoundaryFaceRaster& shared = raster;
    // Bands of 8 rows: enough of them to balance two to a few dozen threads.
    vtkSMPTools::For(0, view.Height, 8, [&](vtkIdType begin, vtkIdType end) {
      shared.Rasterize(static_cast<int>(begin), static_cast<int>(end), scratch.Local(), found.Local());
    });
    for (const std::vector<CellRelation>& part : found)
    {
      relations.insert(relations.end(), part.begin(), part.end());
    }
    BoundaryFaceRaster::SortUnique(relations); // the same set whatever the split
  }
  if (sort.SortsFromBothEnds(static_cast<std::int64_t>(relations.size())))
  {
    // Per round one thread from the back, one from the front (one after the other if there
    // is one thread: the same order).
    sort.OrderFromBothEnds(tets, adjacency, states, view.ViewPoint, view.Parallel, order, [&] {
      vtkSMPTools::For(0, 2, 1, [&](vtkIdType begin, vtkIdType end) {
        for (vtkIdType which = begin; which < end; ++which)
        {
          sort.ReleaseFromEnd(adjacency, states, which == 0 ? MPVOSort::Back : MPVOSort::Front);
        }
      });
    });
    return edgeOn;
  }
  sort.OrderCellStates(tets, adjacency, states, relations.data(), static_cast<std::int64_t>(relations.size()),
    view.ViewPoint, view.Parallel, order);
  return edgeOn;
}

bool ComputeSampleView(vtkCamera* camera, vtkMatrix4x4* modelToWorld, double aspect, int width, int height,
  SampleView& view, std::string& error)
{
  // The matrix is read here, not through a cached inverse, so one edited in place is honoured.
  const double* model = *modelToWorld->Element;
  if (vtkMatrix4x4::Determinant(model) == 0.0)
  {
    error = "The model transform is singular.";
    return false;
  }
  double inverse[16];
  vtkMatrix4x4::Invert(model, inverse);
  view.Parallel = camera->GetParallelProjection() != 0;
  if (view.Parallel)
  {
    // A direction: the linear part only.
    const double* d = camera->GetDirectionOfProjection();
    for (int i = 0; i < 3; ++i)
    {
      view.ViewPoint[i] = inverse[4 * i] * d[0] + inverse[4 * i + 1] * d[1] + inverse[4 * i + 2] * d[2];
    }
  }
  else
  {
    double eye[4] = { 0.0, 0.0, 0.0, 1.0 };
    camera->GetPosition(eye);
    double m[4];
    vtkMatrix4x4::MultiplyPoint(inverse, eye, m);
    if (m[3] == 0.0)
    {
      error = "The model transform sends the eye to infinity.";
      return false;
    }
    for (int i = 0; i < 3; ++i)
    {
      view.ViewPoint[i] = m[i] / m[3];
    }
  }
  view.Width = width;
  view.Height = height;
  vtkMatrix4x4::Multiply4x4(
    *camera->GetCompositeProjectionTransformMatrix(aspect, -1.0, 1.0)->Element, model, view.ModelToNDC);
  return true;
}
}
