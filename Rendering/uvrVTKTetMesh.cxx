#include "uvrVTKTetMesh.h"

#include "vtkCellArray.h"
#include "vtkCellArrayIterator.h"
#include "vtkCellType.h"
#include "vtkCellTypes.h"
#include "vtkDataSet.h"
#include "vtkIdList.h"
#include "vtkNew.h"
#include "vtkPoints.h"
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

std::string NotATetrahedron(vtkIdType cell, int type)
{
  const char* name = vtkCellTypes::GetClassNameFromTypeId(type);
  std::ostringstream message;
  message
    << "Cell " << cell << " is a " << (name ? name : "cell of unknown type") << " (type " << type
    << "), not a tetrahedron: split the mesh into tetrahedra first (vtkCrackFreeTetrahedralize).";
  return message.str();
}

}

vtkMTimeType GeometryModificationTime(vtkDataSet* data)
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

void VTKTetMesh::Clear()
{
  this->Data = nullptr;
  this->Time = 0;
  this->PointCoordinates.clear();
  this->Tets.clear();
}

TetMeshView VTKTetMesh::View() const
{
  return TetMeshView{ this->PointCoordinates.data(),
    static_cast<std::int64_t>(this->PointCoordinates.size() / 3), this->Tets.data(),
    static_cast<std::int64_t>(this->Tets.size() / 4) };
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
  const vtkMTimeType time = GeometryModificationTime(data);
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
  return adj.Neighbors().size() * sizeof(std::int64_t) +
    adj.Neighbors32().size() * sizeof(std::int32_t) +
    adj.TetFaceToInteriorFace().size() * sizeof(std::int32_t) +
    adj.InteriorFaceCells().size() * sizeof(std::int64_t) +
    adj.InteriorFacePlanes().size() * sizeof(FacePlane) + adj.InteriorFaceErrorExponents().size() +
    adj.BoundaryTetFaces().size() * sizeof(std::int64_t) + adj.TetStatuses().size();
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
            "non-manifold triangle): the mesh is cracked there. Merge its points "
            "(vtkCrackFreeTetrahedralize "
            "with MergePoints on).";
  }
  return text.str();
}
}
