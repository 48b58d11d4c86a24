// uvrVTKTetMesh: a vtkDataSet of tetrahedra in the kernels' layout (uvr::TetMeshView) with its
// face adjacency, rebuilt only when the data set, its points or its cells change. Private to
// UVR's modules: uvr::VTKVolumeInput and vtkMPVOVisibilitySort hold one.
#ifndef uvrVTKTetMesh_h
#define uvrVTKTetMesh_h

#include "uvrRenderingModule.h"

#include "uvrFaceAdjacency.h"
#include "uvrTetMesh.h"

#include "vtkDataArray.h"
#include "vtkSmartPointer.h"
#include "vtkType.h"

#include <cstdint>
#include <string>
#include <vector>

class vtkDataSet;

namespace uvr
{
/// What a mesh's geometry was taken from, to tell whether a later data set has the same: for an
/// unstructured grid its points, connectivity, cell types and polyhedron faces, held by reference
/// with their times; for other data sets the object and its whole GetMTime. Same() holds for the
/// same arrays unchanged and for other arrays with equal contents (a reader's next time step reads
/// the same points and cells anew; ParaView hands them over in a new object), so new point or cell
/// data alone never counts as a new mesh. An array changed in place (a newer time) does.
class UVRRENDERING_EXPORT GeometrySnapshot
{
public:
  void Take(vtkDataSet* data);
  bool Same(vtkDataSet* data) const;
  void Clear();

  /// One part of the geometry: the object that holds it (vtkPoints, vtkCellArray, an array) and
  /// the arrays its values are in, each with its time when taken.
  struct Part
  {
    vtkSmartPointer<vtkObject> Holder;
    vtkMTimeType HolderTime = 0;
    std::vector<vtkSmartPointer<vtkDataArray>> Arrays;
    std::vector<vtkMTimeType> ArrayTimes;
  };

private:
  std::vector<Part> Parts;
  vtkDataSet* Other = nullptr; ///< not an unstructured grid: identity only, with OtherTime
  vtkMTimeType OtherTime = 0;
};

class UVRRENDERING_EXPORT VTKTetMesh
{
public:
  /// Copies the mesh and builds its adjacency unless they are current. False when the data set
  /// is not all tetrahedra or the adjacency cannot be built: Error() says why, for the user.
  bool Update(vtkDataSet* data);
  /// Whether the last successful Update rebuilt (rather than reused) the mesh.
  bool WasRebuilt() const { return this->Rebuilt; }
  /// Forget the cached mesh (the next Update rebuilds).
  void Clear();

  TetMeshView View() const;
  /// The tets with their seams joined (uvr::FaceAdjacency::JoinedTets), nullptr when none was:
  /// what the cell walk is given beside View().
  const std::int64_t* JoinedTets() const
  {
    return this->Faces.JoinedTets().empty() ? nullptr : this->Faces.JoinedTets().data();
  }
  const FaceAdjacency& Adjacency() const { return this->Faces; }
  const std::vector<double>& Points() const { return this->PointCoordinates; }
  /// Seconds the last Update spent building the adjacency; 0 when it was reused.
  double GetAdjacencyBuildTime() const { return this->BuildTime; }
  /// Bytes held by the adjacency.
  std::size_t GetAdjacencyMemorySize() const;
  /// Bytes held by the packed points and tets and the adjacency.
  std::size_t GetMemorySize() const
  {
    return this->GetAdjacencyMemorySize() + this->PointCoordinates.capacity() * sizeof(double) +
      this->Tets.capacity() * sizeof(std::int64_t);
  }
  const std::string& Error() const { return this->Message; }
  /// What a user should hear about the mesh once per rebuild (non-manifold faces, unmerged
  /// duplicate points); empty when there is nothing to say.
  std::string Warnings() const;

private:
  GeometrySnapshot Geometry;
  bool Rebuilt = false;
  double BuildTime = 0.0;
  std::vector<double> PointCoordinates;
  std::vector<std::int64_t> Tets;
  FaceAdjacency Faces;
  std::string Message;
};
}

#endif
