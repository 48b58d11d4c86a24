// uvrVTKVolumeInput: a volume as every backend reads it. The input's tetrahedra (its crack-free
// split when it has other cells, if asked), their face adjacency, the scalars as doubles and
// which tets the transfer function makes visible; each part is redone only when what it comes
// from changes. Private to UVR's modules: the mapper (both backends) and vtkCellWalkRayCaster.
#ifndef uvrVTKVolumeInput_h
#define uvrVTKVolumeInput_h

#include "uvrRenderingModule.h"
#include "uvrVTKTetMesh.h"

#include "vtkSmartPointer.h"
#include "vtkType.h"

#include <cstdint>
#include <string>
#include <vector>

class vtkDataArray;
class vtkDataSet;
class vtkUnstructuredGrid;

namespace uvr
{
class TransferFunction;

class UVRRENDERING_EXPORT VTKVolumeInput
{
public:
  VTKVolumeInput();
  ~VTKVolumeInput();

  /// Takes the input's mesh. With splitNonTetrahedra, an input with cells other than tetrahedra
  /// is split by vtkCrackFreeTetrahedralize, kept until its cells or points change (new point or
  /// cell data, a time step, are handed to the kept split); without, it is refused.
  /// False with Error() set on unusable input. Warnings() holds what the user should hear of a
  /// mesh rebuilt by this call (empty otherwise).
  bool UpdateMesh(vtkDataSet* input, bool splitNonTetrahedra);
  /// Takes the scalars (per point, or per cell when cellScalars) of the mesh's data set, component
  /// `component` by uvr::ScalarAt's rule; false with Error() set when the array is too short.
  bool UpdateScalars(vtkDataArray* scalars, bool cellScalars, int component);

  /// The tetrahedra rendered: the input, or its split.
  vtkDataSet* GetTetrahedra() const { return this->Tetrahedra; }
  const VTKTetMesh& GetMesh() const { return this->Mesh; }
  const std::vector<double>& GetScalars() const { return this->Scalars; }
  bool GetCellScalars() const { return this->CellScalars; }
  /// The array's finite range (uvr::FiniteScalarRange): what the intensity blend modes normalise
  /// by, as vtkVolumeRayCaster does.
  const double* GetScalarRange() const { return this->ScalarRange; }
  /// Point scalars for the kernels (nullptr when the scalars are per cell), and cell scalars
  /// (nullptr when per point).
  const double* GetPointScalarValues() const
  {
    return this->CellScalars ? nullptr : this->Scalars.data();
  }
  const double* GetCellScalarValues() const
  {
    return this->CellScalars ? this->Scalars.data() : nullptr;
  }
  /// Tets whose scalars are all finite, counted when first asked after the scalars change.
  vtkIdType GetNumberOfFiniteTets();

  /// Counters that grow whenever the mesh or the scalars change: a consumer that keeps a copy
  /// (a packed kernel, GPU buffers) compares the values it saw.
  std::uint64_t GetMeshVersion() const { return this->MeshVersion; }
  std::uint64_t GetScalarsVersion() const { return this->ScalarsVersion; }

  /// Per tet: 1 when it can contribute under `tf` (finite scalars and some attenuation over its
  /// scalar range), else 0. Kept while the scalars and tf's attenuation nodes stay the same.
  const std::vector<unsigned char>& GetVisibility(const TransferFunction& tf);

  const std::string& GetError() const { return this->Error; }
  const std::string& GetWarnings() const { return this->Warnings; }
  /// Bytes of what this holds for the walk: the tet mesh and its adjacency, the split (when the
  /// input was split), the scalars and the visibility flags.
  std::size_t GetMemorySize() const;
  /// Seconds the last UpdateMesh spent splitting (0 when the split was kept).
  double GetSplitTime() const { return this->SplitSeconds; }
  /// The split's report when the last UpdateMesh split the input (empty otherwise).
  const std::string& GetSplitReport() const { return this->SplitReport; }

private:
  VTKVolumeInput(const VTKVolumeInput&) = delete;
  void operator=(const VTKVolumeInput&) = delete;

  VTKTetMesh Mesh;
  vtkDataSet* Tetrahedra = nullptr;
  vtkSmartPointer<vtkUnstructuredGrid> Split;
  GeometrySnapshot SplitGeometry; ///< of the input the split was made from
  vtkMTimeType SplitTime = 0;     ///< of the whole input, data included, when last passed on
  double SplitSeconds = 0.0;
  std::uint64_t MeshVersion = 0;

  std::vector<double> Scalars;
  double ScalarRange[2] = { 0.0, 1.0 };
  vtkDataArray* ScalarArray = nullptr; ///< identity only, with ScalarTime (MTimes grow globally)
  vtkMTimeType ScalarTime = 0;
  int ScalarComponent = 0;
  bool CellScalars = false;
  vtkIdType FiniteTets = 0;
  std::uint64_t FiniteTetsScalars = 0; ///< the scalars FiniteTets was counted for
  std::uint64_t ScalarsVersion = 0;

  std::vector<unsigned char> Visibility;
  std::vector<double> VisibilityKey; ///< the attenuation nodes Visibility was made for
  std::uint64_t VisibilityScalars = 0;

  std::string Error;
  std::string Warnings;
  std::string SplitReport;
};
}

#endif
