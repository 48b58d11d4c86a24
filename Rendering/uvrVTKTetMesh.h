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

class vtkCamera;
class vtkDataSet;
class vtkMatrix4x4;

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

/// One frame's order, back to front, for every mode: the face tests and the per-tet states over
/// vtkSMPTools, for ImageSpaceExact also the boundary faces ray-tested at view's pixel grid by bands
/// of rows; then, without extra relations, the sort from both ends in rounds over vtkSMPTools (two
/// tasks a round), else the kernel's serial sort. Returns the number of faces seen edge-on; throws
/// what OrderCellStates throws.
vtkIdType SortBackToFront(const VTKTetMesh& mesh, MPVOSort& sort, const SampleView& view, std::vector<std::int64_t>& order);

/// The camera's view of a mesh placed by modelToWorld, in model coordinates: the eye (perspective)
/// or the direction of projection (parallel) in view.ViewPoint and view.Parallel, and model to NDC
/// for a width x height grid with the camera's projection at `aspect` in view.ModelToNDC. False,
/// with `error` set, for a singular matrix or one that sends the eye to infinity.
bool ComputeSampleView(vtkCamera* camera, vtkMatrix4x4* modelToWorld, double aspect, int width, int height,
  SampleView& view, std::string& error);
}

#endif
