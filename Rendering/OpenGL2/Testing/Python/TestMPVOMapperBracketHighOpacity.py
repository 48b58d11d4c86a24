"""vtkMPVOProjectedTetrahedraMapper on the cases the main fidelity matrix leaves out: the quadratic
bracket handed to the mapper as it is read (the mapper splits it with the crack-free filter), with
its cell scalars; and high opacity (ten times the standard attenuation) on SPX and a 20^3 wavelet.

Both backends (OPENGL and CPU), two views (the second for the bracket only), perspective and
parallel, two-point and five-point opacity; PSNR over the covered pixels at 128x128 against the
marched reference of the split mesh. Asserted: each backend reaches BAR dB on every case; VTK's PT
and ray caster on the same cases are stated beside them for the record. The test can fail: the
volume must cover many pixels, and the high-opacity cases must be opaque (mean opacity over the
covered pixels above 0.5).
"""
import uvrtesting as T
import uvr
from uvr import data, scene
from vtkmodules.vtkCommonCore import vtkObject

vtkObject.GlobalWarningDisplayOff()
BAR = 50.0
HIGH_OPACITY_FACTOR = 10.0


def uvr_mapper(backend):
    mapper = uvr.vtkMPVOProjectedTetrahedraMapper()
    mapper.SetBackend(backend)
    return mapper


def covered_mean_alpha(reference):
    alpha = reference.GetPointData().GetArray("Alpha")
    mask = scene.coverage(reference)
    values = [alpha.GetValue(p) for p in range(alpha.GetNumberOfTuples()) if mask.GetValue(p) > 0]
    return len(values), (sum(values) / len(values) if values else 0.0)


worst = {}  # per mapper, the worst PSNR of the cases run (figures, printed when the class ends)


def case(label, drawn, tets, name, association, prop, camera, opaque=False):
    reference = scene.reference(tets, prop, camera, array=name)
    covered, mean_alpha = covered_mean_alpha(reference)
    T.check(covered > 1000, "%s: the volume covers %d pixels" % (label, covered))
    if opaque:
        T.check(mean_alpha > 0.5, "%s: high opacity (mean %.2f over the covered pixels)" % (label, mean_alpha))
    mappers = (("OPENGL", lambda: uvr_mapper(uvr.vtkMPVOProjectedTetrahedraMapper.OPENGL)),
               ("CPU", lambda: uvr_mapper(uvr.vtkMPVOProjectedTetrahedraMapper.CPU)),
               ("VTK PT", lambda: scene.make_vtk_mapper("pt")),
               ("VTK ray caster", lambda: scene.make_vtk_mapper("raycast")))
    for mapper_label, make in mappers:
        # VTK's mappers take the split mesh (they cannot draw quadratic cells); UVR's the one as read.
        grid = drawn if mapper_label in ("OPENGL", "CPU") else tets
        psnr = scene.psnr(reference, scene.render_image(grid, make(), prop, camera, name, association))
        T.figure("%s, %s: PSNR (dB)" % (label, mapper_label), psnr)
        worst[mapper_label] = min(worst.get(mapper_label, 1e9), psnr)
        if mapper_label in ("OPENGL", "CPU"):
            T.check(psnr >= BAR, "%s, %s: %.1f dB >= %.0f" % (label, mapper_label, psnr, BAR))


def check_high_opacity(label, grid, name, assoc):
    for parallel in (False, True):
        camera = scene.standard_camera(grid.GetBounds(), parallel=parallel)
        for opacity in ("two-point", "five-point"):
            prop = scene.standard_property(grid, opacity, name=name)
            prop.SetScalarOpacityUnitDistance(prop.GetScalarOpacityUnitDistance() / HIGH_OPACITY_FACTOR)
            case("%s high opacity %s %s" % (label, "parallel" if parallel else "perspective", opacity),
                 grid, grid, name, assoc, prop, camera, opaque=True)


class TestMPVOMapperBracketHighOpacity(T.TestCase):
    @classmethod
    def tearDownClass(cls):
        # Over the cases that ran.
        for mapper_label, value in worst.items():
            T.figure("worst case, %s: PSNR (dB)" % mapper_label, value)

    def test_bracket(self):
        # The bracket as read (quadratic tets), and its split for the reference and VTK's mappers.
        path = T.data("bracket_quadratic_tets.vtu")
        bracket, bracket_array, association = data.load(path)
        as_read = data.read(path)
        T.check(as_read.GetCellType(0) != 10,
                "the bracket as read is not linear tets (cell type %d)" % as_read.GetCellType(0))
        as_read.GetCellData().SetActiveScalars(bracket_array)
        for view, azimuth, elevation in (("view 1", 30.0, 20.0), ("view 2", -65.0, 40.0)):
            for parallel in (False, True):
                camera = scene.standard_camera(bracket.GetBounds(), azimuth, elevation, parallel=parallel)
                for opacity in ("two-point", "five-point"):
                    prop = scene.standard_property(bracket, opacity, name=bracket_array)
                    case("bracket %s %s %s" % (view, "parallel" if parallel else "perspective", opacity),
                         as_read, bracket, bracket_array, association, prop, camera)

    def test_spx_high_opacity(self):
        spx, spx_array, spx_association = data.load(T.data("SPX.vtu"))
        check_high_opacity("SPX", spx, spx_array, spx_association)

    def test_wavelet_high_opacity(self):
        check_high_opacity("wavelet 20^3", scene.wavelet(20), "RTData", "point")


if __name__ == "__main__":
    T.main()
