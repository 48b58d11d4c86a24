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
#include <cstring>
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

namespace
{
// The parts of an unstructured grid's geometry: points, connectivity, cell types, polyhedron
// faces and their locations (a part is empty where the grid has none).
std::vector<GeometrySnapshot::Part> GeometryParts(vtkUnstructuredGrid* grid)
{
  std::vector<GeometrySnapshot::Part> parts(5);
  auto add =
    [](GeometrySnapshot::Part& part, vtkObject* holder, std::initializer_list<vtkDataArray*> arrays)
  {
    if (!holder)
    {
      return;
    }
    part.Holder = holder;
    part.HolderTime = holder->GetMTime();
    for (vtkDataArray* array : arrays)
    {
      part.Arrays.emplace_back(array);
      part.ArrayTimes.push_back(array ? array->GetMTime() : 0);
    }
  };
  vtkPoints* points = grid->GetPoints();
  add(parts[0], points, { points ? points->GetData() : nullptr });
  vtkCellArray* cells = grid->GetCells();
  add(parts[1], cells,
    { cells ? cells->GetOffsetsArray() : nullptr,
      cells ? cells->GetConnectivityArray() : nullptr });
  add(parts[2], grid->GetCellTypesArray(), { grid->GetCellTypesArray() });
  add(parts[3], grid->GetFaces(), { grid->GetFaces() });
  add(parts[4], grid->GetFaceLocations(), { grid->GetFaceLocations() });
  return parts;
}

// Whether an array now holds what `held` held when taken: the same array unchanged, or another
// with equal values.
bool SameValues(vtkDataArray* now, vtkDataArray* held, vtkMTimeType heldTime)
{
  if (now == held)
  {
    return !now || now->GetMTime() == heldTime;
  }
  if (!now || !held || now->GetDataType() != held->GetDataType() ||
    now->GetNumberOfComponents() != held->GetNumberOfComponents() ||
    now->GetNumberOfTuples() != held->GetNumberOfTuples() || !now->HasStandardMemoryLayout() ||
    !held->HasStandardMemoryLayout() || held->GetMTime() != heldTime)
  {
    return false;
  }
  const std::size_t bytes =
    static_cast<std::size_t>(now->GetNumberOfValues()) * now->GetDataTypeSize();
  return bytes == 0 || std::memcmp(now->GetVoidPointer(0), held->GetVoidPointer(0), bytes) == 0;
}
}

void GeometrySnapshot::Clear()
{
  this->Parts.clear();
  this->Other = nullptr;
  this->OtherTime = 0;
}

void GeometrySnapshot::Take(vtkDataSet* data)
{
  this->Clear();
  auto* grid = vtkUnstructuredGrid::SafeDownCast(data);
  if (grid)
  {
    this->Parts = GeometryParts(grid);
  }
  else
  {
    this->Other = data;
    this->OtherTime = data ? data->GetMTime() : 0;
  }
}

bool GeometrySnapshot::Same(vtkDataSet* data) const
{
  auto* grid = vtkUnstructuredGrid::SafeDownCast(data);
  if (!grid)
  {
    // MTimes are global and increasing, so a new object at a freed address has a newer time.
    return data && this->Parts.empty() && data == this->Other &&
      data->GetMTime() == this->OtherTime;
  }
  if (this->Parts.empty())
  {
    return false;
  }
  const std::vector<Part> now = GeometryParts(grid);
  for (std::size_t k = 0; k < now.size(); ++k)
  {
    const Part& held = this->Parts[k];
    if (now[k].Holder == held.Holder)
    {
      // The same holder: unchanged unless modified since (an in-place edit then Modified()).
      if (now[k].HolderTime != held.HolderTime)
      {
        return false;
      }
      continue;
    }
    if (now[k].Arrays.size() != held.Arrays.size())
    {
      return false;
    }
    for (std::size_t a = 0; a < held.Arrays.size(); ++a)
    {
      if (!SameValues(now[k].Arrays[a], held.Arrays[a], held.ArrayTimes[a]))
      {
        return false;
      }
    }
  }
  return true;
}

void VTKTetMesh::Clear()
{
  this->Geometry.Clear();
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
  if (this->Geometry.Same(data))
  {
    this->Geometry.Take(data); // equal contents: the next frame compares by identity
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
  this->Geometry.Take(data);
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
