"""Meshes with the awkward features of real ones, through every backend, against the marched reference.

Backends: vtkMPVOProjectedTetrahedraMapper with Backend CPU (the cell walk: the default without a
GPU) and OPENGL, and vtkCellWalkRayCaster. Bar: 50 dB covered-pixel PSNR against
vtkMarchedVolumeReference; for the seams also no covered pixel more than 10/255 off.

1. Duplicated seams (the mesh is cracked by ids, whole by coordinates): a cylinder O-grid whose
   seam theta = 0 = 2 pi has two copies of its points, two blocks glued without merging, and
   Testing/Data/AngularSector.vtk (a real sector mesh with duplicated seams), each through
   vtkDataSetTriangleFilter and vtkCrackFreeTetrahedralize without MergePoints; views along the
   seam plane (rays exactly in it: the middle column of a 129-pixel image), across it and oblique.
   Before the seams were joined in the face adjacency the cell walk lost the volume behind a seam
   (AngularSector: 37.0 and 45.2 dB): the bar fails it.
2. Non-finite scalars: NaN, +Inf and -Inf among finite values make the cells that use them
   transparent: every backend against the reference of the mesh without those cells; uvr-render
   renders the file (no "no finite values" refusal) to the same picture as the file without them.
3. The corpus (Testing/Data/Stress, written by Scripts/generate-stress-meshes.py; sections 1 and 3
   read it from there): a pole (an O-grid from radius 0: cells collapsed onto the axis), cells of aspect
   ratio 1000, coordinates offset by 1e6, scaled by 1e-6, and cells 1e-9 in size.
4. One scalar rule on every backend: component -1 ("magnitude") of a one-component array with
   negative values is its signed value (as VTK's colour mapping takes it), for the mapper's CPU
   and OpenGL backends and vtkCellWalkRayCaster alike, and magnitude of a 3-component array is the
   vector's length; both against the reference of the array those rules give.
"""
import functools
import math
import os
import subprocess
import tempfile

import uvrstress as S
import uvrtesting as T
import uvr
from uvr import data, scene
from vtkmodules.util.vtkConstants import VTK_UNSIGNED_CHAR
from vtkmodules.vtkCommonCore import vtkDoubleArray, vtkObject
from vtkmodules.vtkFiltersGeneral import vtkDataSetTriangleFilter
from vtkmodules.vtkIOImage import vtkPNGReader
from vtkmodules.vtkIOXML import vtkXMLUnstructuredGridWriter
from vtkmodules.vtkRenderingCore import vtkCamera

vtkObject.GlobalWarningDisplayOff()
BAR = 50.0
M = uvr.vtkMPVOProjectedTetrahedraMapper
OUT = os.environ.get("UVR_TEST_OUTPUT", tempfile.mkdtemp())
SIZE = (129, 129)


def vtk_split(grid):
    split = vtkDataSetTriangleFilter()
    split.SetInputData(grid)
    split.TetrahedraOnlyOn()
    split.Update()
    return split.GetOutput()


def uvr_split(grid):
    return data.tetrahedralize(grid, merge_points=False)


def camera_at(position, focal, up=(0.0, 0.0, 1.0), parallel=False, scale=1.0):
    c = vtkCamera()
    c.SetPosition(*position)
    c.SetFocalPoint(*focal)
    c.SetViewUp(*up)
    c.SetViewAngle(30.0)
    c.SetParallelProjection(parallel)
    c.SetParallelScale(scale)
    distance = sum((position[k] - focal[k]) ** 2 for k in range(3)) ** 0.5
    c.SetClippingRange(distance * 0.2, distance * 2.0)
    return c


def images(grid, prop, camera, array="s"):
    """{backend: image} for the three backends."""
    out = {}
    for label, backend in (("CPU", M.CPU), ("OPENGL", M.OPENGL)):
        mapper = M()
        mapper.SetBackend(backend)
        out[label] = scene.render_image(grid, mapper, prop, camera, array=array, size=SIZE)
    out["vtkCellWalkRayCaster"] = scene.cellwalk(grid, prop, camera, size=SIZE, array=array)[0]
    return out


def far_off_pixels(reference, image, limit=10.0 / 255.0):
    """Covered pixels with a channel more than limit off the reference."""
    ref = reference.GetPointData().GetScalars()
    img = image.GetPointData().GetScalars()
    cover = scene.coverage(reference)
    # the reference and the cell walk are float in [0, 1]; the window images are 8-bit
    scale = 255.0 if img.GetDataType() == VTK_UNSIGNED_CHAR else 1.0
    count = 0
    for p in range(ref.GetNumberOfTuples()):
        if cover.GetValue(p) == 0:
            continue
        a, b = ref.GetTuple3(p), img.GetTuple3(p)
        if max(abs(a[k] - b[k] / scale) for k in range(3)) > limit:
            count += 1
    return count


def check_all(label, grid, prop, camera, reference_grid=None, pixels=False):
    reference = scene.reference(reference_grid or grid, prop, camera, size=SIZE, array="s")
    for backend, image in images(grid, prop, camera).items():
        value = scene.psnr(reference, image)
        T.figure("%s, %s: PSNR (dB)" % (label, backend), value)
        message = "%s, %s: %.1f dB >= %.0f" % (label, backend, value, BAR)
        ok = value >= BAR
        if pixels:
            off = far_off_pixels(reference, image)
            message += ", %d covered pixels more than 10/255 off (0 allowed)" % off
            ok = ok and off == 0
        T.check(ok, message)


def stress(name):
    """A mesh of the corpus as Testing/Data/Stress holds it (Scripts/generate-stress-meshes.py)."""
    return data.read(T.data(os.path.join("Stress", name + ".vtu")))


# 1. Seams.
def sector():
    grid = data.read(T.data("AngularSector.vtk"))
    name = data.pick_array(grid)[0]
    grid.GetPointData().SetActiveScalars(name)
    grid.GetPointData().GetArray(name).SetName("s")
    return grid


def seam_views(name, grid):
    # the O-grid's seam is the half plane y = 0, x > 0; the blocks' the plane x = 0.5
    if name == "ring":
        return [("along the seam", camera_at((6, 0, 0.5), (0, 0, 0.5))),
                ("along the seam, parallel", camera_at((6, 0, 0.5), (0, 0, 0.5), parallel=True, scale=0.7)),
                ("across the seam", camera_at((0.75, -6, 0.5), (0.75, 0, 0.5))),
                ("oblique", scene.standard_camera(grid.GetBounds()))]
    if name == "blocks":
        return [("along the seam", camera_at((0.5, -5, 0.5), (0.5, 0.5, 0.5))),
                ("along the seam from above", camera_at((0.5, 0.5, 6), (0.5, 0.5, 0.5), up=(0, 1, 0))),
                ("across the seam", camera_at((6, 0.55, 0.45), (0.5, 0.55, 0.45))),
                ("oblique", scene.standard_camera(grid.GetBounds()))]
    return [("azimuth %d elevation %d" % (a, e), scene.standard_camera(grid.GetBounds(), a, e))
            for a, e in ((0, 0), (30, 20), (90, 0))]


def check_seams(name, grid):
    views = seam_views(name, grid)
    for split_label, split in (("vtkDataSetTriangleFilter", vtk_split), ("vtkCrackFreeTetrahedralize", uvr_split)):
        tets = split(grid)
        sort = uvr.vtkMPVOVisibilitySort()
        sort.SetInput(tets)
        sort.SetCamera(views[0][1])
        sort.InitTraversal()
        T.check(sort.GetNumberOfDuplicateBoundaryFaces() > 0,
                "%s through %s: the seam is there (%d coincident boundary faces)"
                % (name, split_label, sort.GetNumberOfDuplicateBoundaryFaces()))
        prop = scene.standard_property(tets, "two-point", name="s")
        for view, camera in views:
            check_all("%s, %s, %s" % (name, split_label, view), tets, prop, camera, pixels=True)


# 2. Non-finite scalars.
@functools.lru_cache(maxsize=None)
def non_finite():
    """(the finite mesh, the mesh with NaN/+-Inf, the mesh without the cells that use them)."""
    finite = uvr_split(S.glued_blocks(8))
    broken, without = S.with_non_finite(finite)
    return finite, broken, without


RENDER = os.path.join(os.environ["UVR_BINARY_DIR"], "bin", "uvr-render")


def render_env():
    """uvr-render's environment: no DISPLAY, as on a headless machine."""
    env = dict(os.environ)
    env.pop("DISPLAY", None)
    return env


# 3. The corpus.
CORPUS = {"pole": "pole (cells collapsed onto the axis)", "aspect-1000": "aspect ratio 1000",
          "offset-1e6": "offset by 1e6", "scaled-1e-6": "scaled by 1e-6", "cells-1e-9": "cells of 1e-9"}


def check_corpus(name):
    label = CORPUS[name]
    tets = uvr_split(stress(name))
    prop = scene.standard_property(tets, "two-point", name="s")
    for view, (a, e) in (("oblique", (30, 20)), ("side", (90, 5))):
        check_all("%s, %s" % (label, view), tets, prop, scene.standard_camera(tets.GetBounds(), a, e))


# 4. One scalar rule.
@functools.lru_cache(maxsize=None)
def signed_mesh():
    """The glued blocks with "s" shifted to negative and positive values, a 3-component "v" = s (0.6, -0.8, 0)
    and its length |s|."""
    signed = uvr_split(stress("glued-blocks"))
    values = signed.GetPointData().GetArray("s")
    shift = 0.5 * (values.GetRange()[0] + values.GetRange()[1])
    for p in range(values.GetNumberOfTuples()):
        values.SetValue(p, values.GetValue(p) - shift)  # negative and positive values
    vectors = vtkDoubleArray()
    vectors.SetName("v")
    vectors.SetNumberOfComponents(3)
    length = vtkDoubleArray()
    length.SetName("length")
    for p in range(values.GetNumberOfTuples()):
        x = values.GetValue(p)
        vectors.InsertNextTuple3(0.6 * x, -0.8 * x, 0.0)
        length.InsertNextValue(abs(x))
    signed.GetPointData().AddArray(vectors)
    signed.GetPointData().AddArray(length)
    return signed


def check_scalar_rule(array, component, expected):
    signed = signed_mesh()
    camera = scene.standard_camera(signed.GetBounds())
    prop = scene.standard_property(signed, "two-point", name=expected)
    reference = scene.reference(signed, prop, camera, size=SIZE, array=expected)
    for label, backend in (("CPU", M.CPU), ("OPENGL", M.OPENGL), ("vtkCellWalkRayCaster", None)):
        if backend is None:
            caster = uvr.vtkCellWalkRayCaster()
            caster.SetInputData(signed)
            caster.SetVolumeProperty(prop)
            caster.SetCamera(camera)
            caster.SetSize(*SIZE)
            caster.SetArrayName(array)
            caster.SetArrayComponent(component)
            caster.Render()
            image = caster.GetOutput()
        else:
            mapper = M()
            mapper.SetBackend(backend)
            mapper.SetScalarComponent(component)
            image = scene.render_image(signed, mapper, prop, camera, array=array, size=SIZE)
        value = scene.psnr(reference, image)
        T.figure("component %d of '%s', %s: PSNR against '%s' (dB)" % (component, array, label, expected), value)
        T.check(value >= BAR, "component %d of '%s' (%d component(s)), %s: renders '%s', %.1f dB >= %.0f"
                % (component, array, signed.GetPointData().GetArray(array).GetNumberOfComponents(), label,
                   expected, value, BAR))


class TestStressMeshes(T.TestCase):
    # 1. Seams.
    def test_seams_ring(self):
        check_seams("ring", stress("ogrid-seam"))

    def test_seams_blocks(self):
        check_seams("blocks", stress("glued-blocks"))

    def test_seams_angular_sector(self):
        check_seams("AngularSector.vtk", sector())

    # 2. Non-finite scalars.
    def test_non_finite_backends(self):
        _, broken, without = non_finite()
        prop = scene.standard_property(broken, "two-point", name="s")
        lo, hi = scene.scalar_range(broken, "s")
        values = [broken.GetPointData().GetArray("s").GetValue(p) for p in range(broken.GetNumberOfPoints())]
        finite_values = [v for v in values if math.isfinite(v)]
        T.check((lo, hi) == (min(finite_values), max(finite_values)) and len(finite_values) < len(values),
                "the default range of an array with NaN and +-Inf is that of its finite values (%g, %g)" % (lo, hi))
        for view, camera in (("oblique", scene.standard_camera(broken.GetBounds())),
                             ("from the side", scene.standard_camera(broken.GetBounds(), 90, 10))):
            check_all("NaN/+Inf/-Inf, %s" % view, broken, prop, camera, reference_grid=without)

    def test_non_finite_uvr_render(self):
        _, broken, without = non_finite()
        lo, hi = scene.scalar_range(broken, "s")
        pngs = {}
        for label, grid in (("with", broken), ("without", without)):
            path = os.path.join(OUT, "stress-nonfinite-%s.vtu" % label)
            writer = vtkXMLUnstructuredGridWriter()
            writer.SetFileName(path)
            writer.SetInputData(grid)
            writer.Write()
            pngs[label] = os.path.join(OUT, "stress-nonfinite-%s.png" % label)
            result = subprocess.run([RENDER, path, "--array", "s", "--range", repr(lo), repr(hi), "--size", "96", "96",
                                     "-o", pngs[label]], capture_output=True, text=True, env=render_env(), timeout=600)
            T.check(result.returncode == 0, "uvr-render on the mesh %s non-finite values: exit 0 (%s)"
                    % (label, (result.stderr or result.stdout).strip().splitlines()[-1:]))
        readers = {}
        for label, png in pngs.items():
            readers[label] = vtkPNGReader()
            readers[label].SetFileName(png)
            readers[label].Update()
        value = uvr.vtkVolumeImageComparison.ComputePSNR(readers["without"].GetOutput(), readers["with"].GetOutput(),
                                                         None)
        T.figure("uvr-render, NaN/+Inf/-Inf against the mesh without those cells: PSNR (dB)", value)
        T.check(value >= BAR,
                "uvr-render: the mesh with NaN/+-Inf renders as the mesh without those cells (%.1f dB)" % value)

    def test_uvr_render_refuses_no_finite_values(self):
        finite = non_finite()[0]
        empty, _ = S.with_non_finite(finite, every=1)
        for p in range(3):
            empty.GetPointData().GetArray("s").SetValue(p, float("nan"))
        path = os.path.join(OUT, "stress-nonfinite-none.vtu")
        writer = vtkXMLUnstructuredGridWriter()
        writer.SetFileName(path)
        writer.SetInputData(empty)
        writer.Write()
        result = subprocess.run([RENDER, path, "--array", "s", "-o", os.path.join(OUT, "none.png")],
                                capture_output=True, text=True, env=render_env(), timeout=600)
        lines = result.stderr.strip().splitlines()
        T.check(result.returncode == 1 and len(lines) == 1 and "no finite values" in lines[0],
                "uvr-render: an array without one finite value is refused in one line (%r)" % lines)

    # 3. The corpus.
    def test_corpus_is_the_generated_one(self):
        T.check(sorted(name for name, _ in S.corpus()) == sorted(f[:-4] for f in os.listdir(T.data("Stress"))
                                                                 if f.endswith(".vtu")),
                "Testing/Data/Stress holds the corpus uvrstress.corpus() generates")

    def test_corpus_pole(self):
        check_corpus("pole")

    def test_corpus_aspect_1000(self):
        check_corpus("aspect-1000")

    def test_corpus_offset_1e6(self):
        check_corpus("offset-1e6")

    def test_corpus_scaled_1e_6(self):
        check_corpus("scaled-1e-6")

    def test_corpus_cells_1e_9(self):
        check_corpus("cells-1e-9")

    # 4. One scalar rule.
    def test_scalar_rule_signed(self):
        check_scalar_rule("s", -1, "s")

    def test_scalar_rule_vector_magnitude(self):
        check_scalar_rule("v", -1, "length")


if __name__ == "__main__":
    T.main()
