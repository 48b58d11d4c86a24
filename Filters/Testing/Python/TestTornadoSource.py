"""The bundled tornado: 6 N^3 positively oriented tets, conforming, the analytic field at every point."""
import math

import uvrtesting as T
import uvr
from vtkmodules.vtkCommonDataModel import vtkTetra, VTK_TETRA
from vtkmodules.vtkFiltersGeometry import vtkGeometryFilter


class TestTornadoSource(T.TestCase):
    def test_mesh_and_field(self):
        for resolution in (1, 3, 6):
            source = uvr.vtkTornadoSource()
            source.SetResolution(resolution)
            source.Update()
            grid = source.GetOutput()
            n = grid.GetNumberOfCells()
            T.check(n == 6 * resolution ** 3, "resolution %d: %d tets == 6 N^3" % (resolution, n))
            T.check(grid.IsHomogeneous() and grid.GetCellType(0) == VTK_TETRA, "resolution %d: tetrahedra only" % resolution)
            volume, negative = 0.0, 0
            for c in range(n):
                ids = grid.GetCell(c).GetPointIds()
                p = [grid.GetPoint(ids.GetId(k)) for k in range(4)]
                a = [[p[k][i] - p[0][i] for i in range(3)] for k in (1, 2, 3)]
                det = (a[0][0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1]) - a[0][1] * (a[1][0] * a[2][2] - a[1][2] * a[2][0])
                       + a[0][2] * (a[1][0] * a[2][1] - a[1][1] * a[2][0]))
                negative += det <= 0
                volume += det / 6.0
            T.check(negative == 0, "resolution %d: every tet positively oriented (%d not)" % (resolution, negative))
            T.check(abs(volume - 1.0) < 1e-12, "resolution %d: volumes sum to the unit cube (%.15f)" % (resolution, volume))
            # Conforming: the boundary is exactly the 6 faces of the cube, 2 N^2 triangles each.
            surface = vtkGeometryFilter()
            surface.SetInputData(grid)
            surface.Update()
            boundary = surface.GetOutput().GetNumberOfCells()
            T.check(boundary == 12 * resolution ** 2, "resolution %d: %d boundary triangles == 12 N^2" % (resolution, boundary))

            scalars = grid.GetPointData().GetScalars()
            worst = 0.0
            for i in range(0, grid.GetNumberOfPoints(), 7):
                v = [0.0, 0.0, 0.0]
                uvr.vtkTornadoSource.EvaluateVelocity(grid.GetPoint(i), 0.0, v)
                worst = max(worst, abs(scalars.GetValue(i) - math.sqrt(sum(x * x for x in v))))
            T.check(worst < 1e-6, "resolution %d: VelocityMagnitude is |EvaluateVelocity| (%.2e)" % (resolution, worst))

    def test_velocity_on_the_core(self):
        # Crawfis's field at a hand-checked point: the core at z = 0 is (0.5, 0.6); at (0.5, 0.6, 0) the
        # distance to it is 0 and z0 = 0.01, so v = (0, 0, scale * z0) with scale = (0.1 + 0.2 - 0.01) / 0.01.
        v = [0.0, 0.0, 0.0]
        uvr.vtkTornadoSource.EvaluateVelocity((0.5, 0.6, 0.0), 0.0, v)
        expected = (0.1 + 0.2 - 0.01) * 1.0 / (0.01 + 1e-8) * 0.01
        T.check(abs(v[0]) < 1e-12 and abs(v[1]) < 1e-12 and abs(v[2] - expected) < 1e-9,
                "velocity on the core axis = (0, 0, %.6f): got (%g, %g, %g)" % (expected, v[0], v[1], v[2]))


if __name__ == "__main__":
    T.main()
