#include "vtkTornadoSource.h"

#include "vtkCellArray.h"
#include "vtkCellType.h"
#include "vtkDoubleArray.h"
#include "vtkFloatArray.h"
#include "vtkIdTypeArray.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkUnstructuredGrid.h"

#include <algorithm>
#include <cmath>

vtkStandardNewMacro(vtkTornadoSource);

vtkTornadoSource::vtkTornadoSource()
{
  this->SetNumberOfInputPorts(0);
}

void vtkTornadoSource::EvaluateVelocity(const double p[3], double time, double v[3])
{
  // Crawfis's field: a vortex of radius r(z) around a core (xc, yc) that drifts with z and time.
  const double x = p[0], y = p[1], z = p[2];
  const double xc = 0.5 + 0.1 * std::sin(0.04 * time + 10.0 * z);
  const double yc = 0.5 + 0.1 * std::cos(0.03 * time + 3.0 * z);
  const double r = 0.1 + 0.4 * z * z + 0.1 * z * std::sin(8.0 * z);
  const double r2 = 0.2 + 0.1 * z;
  const double dx = x - xc, dy = y - yc;
  double distance = std::sqrt(dx * dx + dy * dy);
  double scale = std::fabs(r - distance);
  scale = scale > r2 ? 0.8 - scale : 1.0;
  const double z0 = std::max(0.0, 0.1 * (0.1 - distance * z));
  distance = std::sqrt(distance * distance + z0 * z0);
  scale = (r + r2 - distance) * scale / (distance + 1e-8) / (1.0 + z);
  v[0] = scale * dy + 0.1 * dx;
  v[1] = -scale * dx + 0.1 * dy;
  v[2] = scale * z0;
}

int vtkTornadoSource::RequestData(
  vtkInformation*, vtkInformationVector**, vtkInformationVector* outputVector)
{
  vtkUnstructuredGrid* output = vtkUnstructuredGrid::GetData(outputVector);
  const vtkIdType n = this->Resolution;
  const vtkIdType np = n + 1;

  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  points->SetNumberOfPoints(np * np * np);
  vtkNew<vtkFloatArray> velocity;
  velocity->SetName("Velocity");
  velocity->SetNumberOfComponents(3);
  velocity->SetNumberOfTuples(np * np * np);
  vtkNew<vtkFloatArray> magnitude;
  magnitude->SetName("VelocityMagnitude");
  magnitude->SetNumberOfTuples(np * np * np);

  for (vtkIdType k = 0; k < np; ++k)
  {
    for (vtkIdType j = 0; j < np; ++j)
    {
      for (vtkIdType i = 0; i < np; ++i)
      {
        const vtkIdType id = i + np * (j + np * k);
        const double p[3] = { static_cast<double>(i) / n, static_cast<double>(j) / n,
          static_cast<double>(k) / n };
        double v[3];
        EvaluateVelocity(p, this->Time, v);
        points->SetPoint(id, p);
        velocity->SetTuple(id, v);
        magnitude->SetValue(
          id, static_cast<float>(std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2])));
      }
    }
    this->UpdateProgress(0.5 * (k + 1) / np);
  }

  // Kuhn split: the six monotone paths from corner 0 to corner 7 of a cube.
  // All six tets share the main diagonal, and every cube face is cut along the
  // diagonal through its lowest corner, so neighbouring cubes agree.
  static const int kKuhnPaths[6][3] = { { 0, 1, 2 }, { 0, 2, 1 }, { 1, 0, 2 }, { 1, 2, 0 },
    { 2, 0, 1 }, { 2, 1, 0 } };
  static const bool kOddPath[6] = { false, true, true, false, false, true };
  vtkNew<vtkIdTypeArray> connectivity;
  connectivity->SetNumberOfValues(6 * 4 * n * n * n);
  vtkIdType* conn = connectivity->GetPointer(0);
  for (vtkIdType k = 0; k < n; ++k)
  {
    for (vtkIdType j = 0; j < n; ++j)
    {
      for (vtkIdType i = 0; i < n; ++i)
      {
        for (int t = 0; t < 6; ++t)
        {
          vtkIdType ijk[3] = { i, j, k };
          vtkIdType ids[4];
          ids[0] = ijk[0] + np * (ijk[1] + np * ijk[2]);
          for (int step = 0; step < 3; ++step)
          {
            ++ijk[kKuhnPaths[t][step]];
            ids[step + 1] = ijk[0] + np * (ijk[1] + np * ijk[2]);
          }
          if (kOddPath[t])
          {
            std::swap(ids[2], ids[3]); // keep every tet positively oriented
          }
          conn = std::copy(ids, ids + 4, conn);
        }
      }
    }
    this->UpdateProgress(0.5 + 0.5 * (k + 1) / n);
  }
  vtkNew<vtkIdTypeArray> offsets;
  offsets->SetNumberOfValues(6 * n * n * n + 1);
  for (vtkIdType c = 0; c <= 6 * n * n * n; ++c)
  {
    offsets->SetValue(c, 4 * c);
  }
  vtkNew<vtkCellArray> cells;
  cells->SetData(offsets, connectivity);

  output->SetPoints(points);
  output->SetCells(VTK_TETRA, cells);
  output->GetPointData()->AddArray(velocity);
  output->GetPointData()->SetScalars(magnitude);
  return 1;
}

void vtkTornadoSource::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Resolution: " << this->Resolution << "\n";
  os << indent << "Time: " << this->Time << "\n";
}
