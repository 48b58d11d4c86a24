// uvrVTKTetMesh: a vtkDataSet of tetrahedra in the kernels' layout (uvr::TetMeshView) with its
// face adjacency, rebuilt only when the data set, its points or its cells change; and one frame's
// MPVO order over it, the face tests spread over vtkSMPTools. Private to UVR::Rendering: the
// mapper, the visibility sort and the cell-walk ray caster share it.
#ifndef uvrVTKTetMesh_h
#define uvrVTKTetMesh_h

#include "uvrFaceAdjacency.h"
#include "uvrMPVOSort.h"
#include "uvrSampleView.h"
#include "uvrTetMesh.h"

#include "vtkType.h"

#include <cstdint>
#include <string>
#include <vector>

class vtkDataSet;

namespace uvr
{
class VTKTetMesh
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

/// One frame's order, back to front: the face tests and the per-tet states over vtkSMPTools,
/// then the kernel's serial topological sort (MPVOSort::OrderCellStates). viewPoint is the eye
/// (perspective) or the direction of projection (parallel), in model coordinates. Returns the
/// number of faces seen edge-on; throws what OrderCellStates throws, and std::invalid_argument
/// for mode ImageSpaceExact, which needs the overload with a SampleView.
vtkIdType SortBackToFront(const VTKTetMesh& mesh, MPVOSort& sort, const double viewPoint[3], bool parallel,
  std::vector<std::uint8_t>& faceOrders, std::vector<std::int64_t>& order);
/// The same for every mode, the view point and projection from `view`; for ImageSpaceExact the
/// boundary faces are also ray-tested at view's pixel grid, over vtkSMPTools by bands of rows.
vtkIdType SortBackToFront(const VTKTetMesh& mesh, MPVOSort& sort, const SampleView& view,
  std::vector<std::uint8_t>& faceOrders, std::vector<std::int64_t>& order);
}

#endif
