#include "vtkTetMeshVerifier.h"

#include "uvrCoincidentFaces.h"
#include "uvrDataSetCells.h"
#include "uvrTetMeshVerifier.h"

#include "vtkCellType.h"
#include "vtkDataSet.h"
#include "vtkIdList.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkUnstructuredGrid.h"

#include <algorithm>
#include <array>
#include <sstream>
#include <vector>

vtkStandardNewMacro(vtkTetMeshVerifier);

namespace
{
// Triangles used by exactly one tet (sorted id triples), for the seam test.
std::vector<std::array<std::int64_t, 3>> OnceUsedTriangles(const std::vector<std::int64_t>& tets)
{
  std::vector<std::array<std::int64_t, 3>> faces;
  faces.reserve(tets.size());
  for (std::size_t t = 0; t + 3 < tets.size(); t += 4)
  {
    for (const auto& f : uvr::kTetFaceVertices)
    {
      std::array<std::int64_t, 3> key = { tets[t + f[0]], tets[t + f[1]], tets[t + f[2]] };
      std::sort(key.begin(), key.end());
      faces.push_back(key);
    }
  }
  std::sort(faces.begin(), faces.end());
  std::vector<std::array<std::int64_t, 3>> once;
  for (std::size_t i = 0; i < faces.size();)
  {
    std::size_t j = i + 1;
    while (j < faces.size() && faces[j] == faces[i])
    {
      ++j;
    }
    if (j - i == 1)
    {
      once.push_back(faces[i]);
    }
    i = j;
  }
  return once;
}
}

bool vtkTetMeshVerifier::Verify(vtkUnstructuredGrid* grid, vtkDataSet* original)
{
  this->NumberOfTets = this->NumberOfOtherCells = this->InvalidTets = this->InteriorTriangles = 0;
  this->BoundaryTriangles = this->NonManifoldTriangles = this->SameSideTriangles = 0;
  this->OriginalBoundaryTriangles = this->Cracks = this->UncoveredBoundary =
    this->BoundaryMismatch = 0;
  this->InvertedTets = this->ZeroVolumeTets = this->CoincidentBoundaryTriangles = 0;
  this->TotalVolume = this->AbsoluteVolume = 0.0;
  this->BoundaryGiven = false;
  this->Clean = false;
  this->Summary = "no mesh";
  if (!grid)
  {
    vtkErrorMacro("No tetrahedral grid to verify.");
    return false;
  }

  std::vector<double> storage;
  const vtkIdType numberOfPoints = grid->GetNumberOfPoints();
  const double* points =
    numberOfPoints > 0 ? uvr::vtkinternal::CoordinatesAsDoubles(grid, storage) : nullptr;

  std::vector<std::int64_t> tets;
  tets.reserve(4 * static_cast<std::size_t>(grid->GetNumberOfCells()));
  vtkNew<vtkIdList> scratch;
  for (vtkIdType c = 0; c < grid->GetNumberOfCells(); ++c)
  {
    vtkIdType npts;
    const vtkIdType* pts;
    grid->GetCellPoints(c, npts, pts, scratch);
    if (grid->GetCellType(c) != VTK_TETRA || npts != 4)
    {
      ++this->NumberOfOtherCells;
      continue;
    }
    tets.insert(tets.end(), pts, pts + 4);
  }

  // The exact coincidence map of the tets' points: for merging, and for the seam test.
  std::vector<std::int64_t> coincidence;
  const vtkIdType duplicates =
    points ? uvr::vtkinternal::ExactCoincidenceMap(points, numberOfPoints, coincidence) : 0;
  const std::int64_t* map = nullptr;
  if (this->MergeCoincidentPoints && duplicates > 0)
  {
    map = coincidence.data();
    for (std::int64_t& id : tets)
    {
      if (id >= 0 && id < numberOfPoints)
      {
        id = map[id];
      }
    }
  }

  std::vector<std::int64_t> boundary;
  if (original)
  {
    if (original->GetNumberOfPoints() > numberOfPoints)
    {
      vtkErrorMacro(
        "The original has more points than the tets: it cannot be the input of this split.");
    }
    else
    {
      this->BoundaryGiven = true;
      const uvr::vtkinternal::CellSource cells(original);
      // The filter's rule identifies the coincident points of collapsed cells even without merging.
      std::vector<std::int64_t> collapse;
      if (!map && duplicates > 0)
      {
        uvr::vtkinternal::CollapseMap(cells, coincidence, collapse);
      }
      uvr::vtkinternal::BoundaryFaces faces;
      uvr::vtkinternal::CollectBoundaryFaces(
        cells, map ? map : (collapse.empty() ? nullptr : collapse.data()),
        [](vtkIdType, const std::vector<std::int64_t>&) { return true; }, faces);
      std::vector<std::int64_t> triangles;
      for (std::int64_t f = 0; f < faces.NumberOfFaces(); ++f)
      {
        triangles.clear();
        uvr::vtkinternal::TriangulateFaceByRule(faces.FaceIds.data() + faces.FaceOffsets[f],
          static_cast<int>(faces.FaceOffsets[f + 1] - faces.FaceOffsets[f]),
          faces.FromPolyhedron[f] != 0, points, triangles);
        for (std::size_t t = 0; t + 2 < triangles.size(); t += 3)
        {
          const std::int64_t a = triangles[t], b = triangles[t + 1], c = triangles[t + 2];
          // Collapsed cells repeat ids: their degenerate triangles bound nothing.
          if (a != b && b != c && a != c)
          {
            boundary.insert(boundary.end(), { a, b, c });
          }
        }
      }
      this->OriginalBoundaryTriangles = static_cast<vtkIdType>(boundary.size() / 3);
    }
  }

  uvr::TetMeshView view;
  view.Points = points;
  view.NumberOfPoints = numberOfPoints;
  view.Tets = tets.data();
  view.NumberOfTets = static_cast<std::int64_t>(tets.size() / 4);
  const uvr::TetMeshReport report =
    uvr::TetMeshVerifier::Verify(view, this->BoundaryGiven ? boundary.data() : nullptr,
      static_cast<std::int64_t>(boundary.size() / 3));

  // A seam: two boundary triangles with other ids but the same three points.
  if (duplicates > 0 && !map)
  {
    // Triangles with an id out of range (invalid tets) lie on no other: they are left out.
    std::vector<std::int64_t> ids, offsets(1, 0);
    for (const auto& triangle : OnceUsedTriangles(tets))
    {
      if (std::all_of(triangle.begin(), triangle.end(),
            [numberOfPoints](std::int64_t id) { return id >= 0 && id < numberOfPoints; }))
      {
        ids.insert(ids.end(), triangle.begin(), triangle.end());
        offsets.push_back(static_cast<std::int64_t>(ids.size()));
      }
    }
    this->CoincidentBoundaryTriangles = uvr::CountCoincidentFaces(ids.data(), offsets.data(),
      static_cast<std::int64_t>(offsets.size()) - 1, coincidence.data(), false);
  }

  this->NumberOfTets = report.NumberOfTets;
  this->InvalidTets = report.InvalidTets;
  this->InteriorTriangles = report.InteriorTriangles;
  this->BoundaryTriangles = report.BoundaryTriangles;
  this->NonManifoldTriangles = report.NonManifoldTriangles;
  this->SameSideTriangles = report.SameSideTriangles;
  this->Cracks = report.Cracks;
  this->UncoveredBoundary = report.UncoveredBoundary;
  this->BoundaryMismatch = report.BoundaryMismatch;
  this->InvertedTets = report.InvertedTets;
  this->ZeroVolumeTets = report.ZeroVolumeTets;
  this->TotalVolume = report.TotalVolume;
  this->AbsoluteVolume = report.AbsoluteVolume;
  this->Clean =
    report.IsClean() && this->NumberOfOtherCells == 0 && this->CoincidentBoundaryTriangles == 0;

  std::ostringstream os;
  os << report.NumberOfTets << " tets, volume " << report.TotalVolume << ", "
     << report.BoundaryTriangles << " boundary triangles";
  if (this->BoundaryGiven)
  {
    os << " (original boundary " << this->OriginalBoundaryTriangles << ")";
  }
  const auto item = [&](const char* name, vtkIdType value)
  {
    if (value != 0)
    {
      os << ", " << name << " " << value;
    }
  };
  item("non-tetrahedral cells", this->NumberOfOtherCells);
  item("invalid", this->InvalidTets);
  item("non-manifold triangles", this->NonManifoldTriangles);
  item("same-side triangles", this->SameSideTriangles);
  item("cracks", this->Cracks);
  item("uncovered boundary", this->UncoveredBoundary);
  item("inverted", this->InvertedTets);
  item("zero-volume", this->ZeroVolumeTets);
  item("coincident boundary triangles (unmerged seam)", this->CoincidentBoundaryTriangles);
  os << (this->Clean ? " (clean)" : " (NOT clean)");
  this->Summary = os.str();
  return this->Clean;
}

void vtkTetMeshVerifier::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "MergeCoincidentPoints: " << (this->MergeCoincidentPoints ? "On" : "Off") << "\n";
  os << indent << "NumberOfTets: " << this->NumberOfTets << "\n";
  os << indent << "NumberOfOtherCells: " << this->NumberOfOtherCells << "\n";
  os << indent << "InvalidTets: " << this->InvalidTets << "\n";
  os << indent << "InteriorTriangles: " << this->InteriorTriangles << "\n";
  os << indent << "BoundaryTriangles: " << this->BoundaryTriangles << "\n";
  os << indent << "NonManifoldTriangles: " << this->NonManifoldTriangles << "\n";
  os << indent << "SameSideTriangles: " << this->SameSideTriangles << "\n";
  os << indent << "BoundaryGiven: " << this->BoundaryGiven << "\n";
  os << indent << "OriginalBoundaryTriangles: " << this->OriginalBoundaryTriangles << "\n";
  os << indent << "Cracks: " << this->Cracks << "\n";
  os << indent << "UncoveredBoundary: " << this->UncoveredBoundary << "\n";
  os << indent << "BoundaryMismatch: " << this->BoundaryMismatch << "\n";
  os << indent << "InvertedTets: " << this->InvertedTets << "\n";
  os << indent << "ZeroVolumeTets: " << this->ZeroVolumeTets << "\n";
  os << indent << "CoincidentBoundaryTriangles: " << this->CoincidentBoundaryTriangles << "\n";
  os << indent << "TotalVolume: " << this->TotalVolume << "\n";
  os << indent << "AbsoluteVolume: " << this->AbsoluteVolume << "\n";
  os << indent << "Clean: " << this->Clean << "\n";
  os << indent << "Summary: " << this->Summary << "\n";
}
