// uvrVTKTetMesh: a vtkDataSet of tetrahedra in the kernels' layout (uvr::TetMeshView) with its
// face adjacency, rebuilt only when the data set, its points or its cells change. Private to
// UVR's modules: uvr::VTKVolumeInput and vtkMPVOVisibilitySort hold one.
#ifndef uvrVTKTetMesh_h
#define uvrVTKTetMesh_h

#include "uvrRenderingModule.h"

#include "uvrFaceAdjacency.h"
#include "uvrTetMesh.h"

#include "vtkType.h"

#include <cstdint>
#include <string>
#include <vector>

class vtkDataSet;

namespace uvr
{
/// The time of a data set's geometry: for an unstructured grid the latest of its own time, its
/// points', its connectivity's and its cell types' (not its point and cell data: new scalars,
/// a time step, leave the mesh as it is); for other data sets their whole GetMTime.
UVRRENDERING_EXPORT vtkMTimeType GeometryModificationTime(vtkDataSet* data);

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
  const std::string& Error() const { return this->Message; }
  /// What a user should hear about the mesh once per rebuild (non-manifold faces, unmerged
  /// duplicate points); empty when there is nothing to say.
  std::string Warnings() const;

private:
  vtkDataSet* Data = nullptr;
  vtkMTimeType Time = 0;
  bool Rebuilt = false;
  double BuildTime = 0.0;
  std::vector<double> PointCoordinates;
  std::vector<std::int64_t> Tets;
  FaceAdjacency Faces;
  std::string Message;
};
}

#endif
