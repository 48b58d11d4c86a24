#include "uvrVTKVisibilityOrder.h"

#include "uvrImageSpaceOrder.h"
#include "uvrVTKTetMesh.h"

#include "vtkSMPThreadLocal.h"
#include "vtkSMPTools.h"

#include <stdexcept>

namespace uvr
{
namespace
{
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

vtkIdType SortBackToFront(
  const VTKTetMesh& mesh, MPVOSort& sort, const SampleView& view, std::vector<std::int64_t>& order)
{
  const FaceAdjacency& adjacency = mesh.Adjacency();
  const TetMeshView tets = mesh.View();
  if (adjacency.GetNumberOfTets() != tets.NumberOfTets)
  {
    throw std::invalid_argument(
      "uvr::SortBackToFront: the face adjacency was built for another mesh");
  }
  MPVOSort::CellState* states = sort.CellStates(tets.NumberOfTets);
  CellStateTests tests{ &adjacency, view.ViewPoint, view.Parallel, sort.FaceOrderScratch(adjacency),
    states, {} };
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
    vtkSMPTools::For(0, view.Height, 8,
      [&](vtkIdType begin, vtkIdType end)
      {
        shared.Rasterize(
          static_cast<int>(begin), static_cast<int>(end), scratch.Local(), found.Local());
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
    sort.OrderFromBothEnds(tets, adjacency, states, view.ViewPoint, view.Parallel, order,
      [&](auto&& releaseEnd)
      {
        vtkSMPTools::For(0, 2, 1,
          [&](vtkIdType begin, vtkIdType end)
          {
            for (vtkIdType which = begin; which < end; ++which)
            {
              releaseEnd(which == 0 ? MPVOSort::Back : MPVOSort::Front);
            }
          });
      });
    return edgeOn;
  }
  sort.OrderCellStates(tets, adjacency, states, relations.data(),
    static_cast<std::int64_t>(relations.size()), view.ViewPoint, view.Parallel, order);
  return edgeOn;
}
}
