"""The UVR ParaView plugin in pvpython: "MPVO Volume" against ParaView's own Bunyk ray caster,
and against a stored, reviewed baseline.

Run: with-xvfb.sh pvpython --force-offscreen-rendering TestParaViewPlugin.py [TestParaViewPlugin.test_hexa]
(UVR_BINARY_DIR = the build; the plugin from PV_PLUGIN_PATH, UVR_PARAVIEW_PLUGIN or the build).

- The plugin loads; "MPVO Volume" is a representation type of unstructured grids; its active
  mapper is vtkMPVOProjectedTetrahedraMapper; the Crack-Free Tetrahedralize filter exists;
  MPVOSortMode / MPVOIntegrationMode reach the mapper, MPVOBlendMode "Maximum intensity" and
  "Absorption" reach it and give vtkCellWalkRayCaster's picture of that mode (40 dB over the
  whole image), MPVOBackend "OpenGL" with
  MPVOProjectionMethod "Shirley-Tuchman" reaches it and renders 40 dB against the reference,
  MPVOMapper switches to VTK's PT; "Color By" a component or the magnitude of a 3- and a
  6-component array reaches the mapper (GetLastScalarComponent) and draws.
- hexa.vtk straight into "MPVO Volume": the CPU backend walks the hexahedra unsplit
  (GetLastRenderNative), 35 dB against the marched reference; MPVOSplitCells reaches the mapper.
- SPX.vtu (12,936 tets) and hexa.vtk (10,648 hexahedra, through Crack-Free Tetrahedralize), the
  standard scene (two-point opacity), 256 x 256: "MPVO Volume" against "Volume" with
  SelectMapper "Bunyk ray cast", PSNR over the pixels either covers >= 35 dB. (Bunyk is not
  exact either: 34 dB against the marched reference on SPX, measured when the project began.)
- The MPVO picture of SPX against Testing/Data/Baseline/ParaViewMPVOVolumeSPX.png with
  vtkTesting (threshold 0.05). UVR_UPDATE_BASELINES=1 writes a new one into the output folder.
- Each MPVO picture against UVR's marched reference (vtkMarchedVolumeReference, exact) of the
  same scene, over the reference's coverage: a figure, checked >= 35 dB.
"""
import os
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import uvrparaview as P  # noqa: E402  (sets sys.path for uvr)
import uvrtesting as T  # noqa: E402
from paraview import simple as pv  # noqa: E402
import uvr  # noqa: E402,F401  (wraps UVR's mapper classes for the objects we inspect)

OUT = os.environ.get("UVR_TEST_OUTPUT", tempfile.mkdtemp())
os.makedirs(OUT, exist_ok=True)
SIZE = (256, 256)
THRESHOLD = 0.05


def reference_of(source, array, bounds):
    """UVR's marched reference of the scene, from the pipeline's output on this process."""
    from uvr import scene
    from paraview import servermanager
    grid = servermanager.Fetch(source)
    grid.GetPointData().SetActiveScalars(array)
    prop = scene.standard_property(grid, "two-point", name=array)
    return scene.reference(grid, prop, scene.standard_camera(bounds), SIZE, array=array)


def compare(label, source, array, baseline_name=None):
    view = P.make_view(SIZE)
    bounds = P.bounds(source)
    P.set_standard_camera(view, bounds)

    display = P.show(source, view, array, "MPVO Volume")
    T.check("MPVO Volume" in display.Representation.Available,
            "%s: 'MPVO Volume' is among the representation types" % label)
    active = display.SMProxy.GetClientSideObject().GetActiveRepresentation()
    T.check(active.GetClassName() == "vtkMPVOVolumeRepresentation",
            "%s: the active representation is vtkMPVOVolumeRepresentation (%s)" % (label, active.GetClassName()))
    mapper = active.GetActiveVolumeMapper()
    T.check(mapper.GetClassName() == "vtkMPVOProjectedTetrahedraMapper",
            "%s: its active mapper is vtkMPVOProjectedTetrahedraMapper (%s)" % (label, mapper.GetClassName()))
    mpvo_png = os.path.join(OUT, baseline_name or "ParaViewMPVOVolume%s.png" % label)
    mpvo = P.screenshot(view, mpvo_png)
    T.figure("%s: MPVO tets drawn" % label, mapper.GetNumberOfTetsDrawn())
    from paraview import servermanager
    cells = servermanager.Fetch(source).GetNumberOfCells()
    drawn = mapper.GetNumberOfTetsDrawn()
    # Every tet of SPX has finite scalars; a split mesh (hexa.vtk) draws up to 6 tets a cell.
    T.check(drawn == cells if label == "SPX" else 0 < drawn <= 6 * cells,
            "%s: the MPVO mapper drew %d tets (%d cells)" % (label, drawn, cells))
    pv.Hide(source, view)

    display = P.show(source, view, array, "Volume", mapper="Bunyk ray cast")
    bunyk = P.screenshot(view, os.path.join(OUT, "ParaViewBunyk%s.png" % label))
    pv.Hide(source, view)

    value, pixels = P.psnr(bunyk, mpvo)
    T.figure("%s: MPVO Volume vs Bunyk ray cast, PSNR over %d covered pixels" % (label, pixels), value, "dB")
    T.check(pixels > 0.1 * SIZE[0] * SIZE[1], "%s: the volume covers %d pixels" % (label, pixels))
    T.check(value >= 35.0, "%s: MPVO Volume matches Bunyk ray cast (%.2f dB >= 35 dB)" % (label, value))

    reference = reference_of(source, array, bounds)
    from uvr import scene
    value = scene.psnr(reference, mpvo)
    T.figure("%s: MPVO Volume vs UVR's marched reference, PSNR" % label, value, "dB")
    T.check(value >= 35.0, "%s: MPVO Volume matches the marched reference (%.2f dB >= 35 dB)" % (label, value))
    T.figure("%s: Bunyk ray cast vs UVR's marched reference, PSNR" % label, scene.psnr(reference, bunyk), "dB")
    pv.Delete(view)
    if baseline_name:
        T.check_baseline(baseline_name, mpvo_png, OUT, THRESHOLD)
    return mpvo, reference


def options(label, source, array, mpvo, reference):
    """The representation's own properties reach its mappers and change the picture sensibly."""
    from uvr import scene
    view = P.make_view(SIZE)
    P.set_standard_camera(view, P.bounds(source))
    display = P.show(source, view, array, "MPVO Volume")
    active = display.SMProxy.GetClientSideObject().GetActiveRepresentation()
    P.check_mpvo_panel(display, view, T.check)
    display.MPVOSortMode = "MPVONC, deferred boundary"
    display.MPVOIntegrationMode = "Averaged"
    image = P.screenshot(view, os.path.join(OUT, "ParaViewMPVOOptions%s.png" % label))
    mapper = active.GetActiveVolumeMapper()
    T.check(mapper.GetSortMode() == 2 and mapper.GetIntegrationMode() == 1,
            "%s: MPVOSortMode and MPVOIntegrationMode reach the mapper (%d, %d)"
            % (label, mapper.GetSortMode(), mapper.GetIntegrationMode()))
    value, _ = P.psnr(mpvo, image)
    T.figure("%s: deferred boundary + averaged vs MPVONC + exact, PSNR" % label, value, "dB")
    T.figure("%s: deferred boundary + averaged vs the marched reference, PSNR" % label,
             scene.psnr(reference, image), "dB")
    display.MPVOSortMode = "Image-space exact"
    display.MPVOIntegrationMode = "Exact"
    image = P.screenshot(view, os.path.join(OUT, "ParaViewMPVOExactOrder%s.png" % label))
    T.check(mapper.GetSortMode() == mapper.IMAGE_SPACE_EXACT,
            "%s: MPVOSortMode 'Image-space exact' reaches the mapper (%d)" % (label, mapper.GetSortMode()))
    value = scene.psnr(reference, image)
    T.figure("%s: image-space exact order vs the marched reference, PSNR" % label, value, "dB")
    T.check(value >= 40.0, "%s: the image-space exact order renders (%.1f dB >= 40 against the reference)"
            % (label, value))
    # Blend modes: the property reaches the mapper and gives the caster's picture of that mode.
    from paraview import servermanager
    grid = servermanager.Fetch(source)
    prop = scene.standard_property(grid, "two-point", name=array)
    camera = scene.standard_camera(P.bounds(source))
    for text, blend in (("Maximum intensity", "maximum"), ("Absorption", "absorption")):
        display.MPVOBlendMode = text
        image = P.screenshot(view, os.path.join(OUT, "ParaViewMPVOBlend%s%s.png" % (blend, label)))
        walk = scene.cellwalk(grid, prop, camera, SIZE, array=array, blend=blend)[0]
        value = scene.psnr(walk, image, covered=False)
        T.figure("%s: MPVOBlendMode '%s' vs vtkCellWalkRayCaster, PSNR" % (label, text), value, "dB")
        T.check(mapper.GetBlendMode() == scene.BLEND_MODES[blend] and value >= 40.0,
                "%s: MPVOBlendMode '%s' reaches the mapper (%d) and draws that mode (%.1f dB >= 40)"
                % (label, text, mapper.GetBlendMode(), value))
    display.MPVOBlendMode = "Composite"
    display.MPVOBackend = "OpenGL"
    display.MPVOProjectionMethod = "Shirley-Tuchman"
    image = P.screenshot(view, os.path.join(OUT, "ParaViewMPVOShirleyTuchman%s.png" % label))
    T.check(mapper.GetBackend() == mapper.OPENGL and mapper.GetLastBackend() == mapper.OPENGL
            and mapper.GetProjectionMethod() == mapper.SHIRLEY_TUCHMAN,
            "%s: MPVOBackend 'OpenGL' and MPVOProjectionMethod 'Shirley-Tuchman' reach the mapper (%d, %d, %d)"
            % (label, mapper.GetBackend(), mapper.GetLastBackend(), mapper.GetProjectionMethod()))
    value = scene.psnr(reference, image)
    T.figure("%s: OpenGL backend, Shirley-Tuchman vs the marched reference, PSNR" % label, value, "dB")
    T.check(value >= 40.0, "%s: the OpenGL Shirley-Tuchman projection renders (%.1f dB >= 40 against the "
            "reference)" % (label, value))
    display.MPVOBackend = "Auto"
    display.MPVOProjectionMethod = "Back faces"
    display.MPVOMapper = "MPVO sort + VTK PT"
    image = P.screenshot(view, os.path.join(OUT, "ParaViewMPVOSortVTKPT%s.png" % label))
    name = active.GetActiveVolumeMapper().GetClassName()
    T.check("ProjectedTetrahedraMapper" in name and "MPVO" not in name,
            "%s: MPVOMapper 'MPVO sort + VTK PT' makes VTK's PT mapper active (%s)" % (label, name))
    value = scene.psnr(reference, image)
    T.figure("%s: MPVO sort + VTK PT vs the marched reference, PSNR" % label, value, "dB")
    T.check(value >= 20.0, "%s: MPVO sort + VTK PT draws the volume (%.2f dB >= 20 dB)" % (label, value))
    pv.Delete(view)


class TestParaViewPlugin(T.TestCase):
    @classmethod
    def setUpClass(cls):
        # The filter's constructor, kept as a plain function (not a method of the test).
        cls.CrackFreeTetrahedralize = staticmethod(P.load_plugin())

    def test_color_by_component(self):
        # "Color By" a component or the magnitude reaches UVR's mapper through the colour map's
        # VectorMode, also for a 6-component array (ParaView's own Volume crashes on one).
        from uvr import scene
        from vtkmodules.vtkCommonCore import vtkFloatArray
        grid = scene.wavelet(10)
        rt = grid.GetPointData().GetArray("RTData")
        for name, components in (("three", 3), ("six", 6)):
            values = vtkFloatArray()
            values.SetName(name)
            values.SetNumberOfComponents(components)
            for i in range(grid.GetNumberOfPoints()):
                x, y, z = grid.GetPoint(i)
                values.InsertNextTuple((rt.GetValue(i), 20 * x, 20 * y, 20 * z, x * y, rt.GetValue(i) + z)[:components])
            grid.GetPointData().AddArray(values)
        source = pv.TrivialProducer()
        source.GetClientSideObject().SetOutput(grid)
        view = P.make_view((128, 128))
        display = pv.Show(source, view)
        display.SetRepresentationType("MPVO Volume")
        P.set_standard_camera(view, grid.GetBounds())
        mapper = display.SMProxy.GetClientSideObject().GetActiveRepresentation().GetActiveVolumeMapper()
        pictures = {}
        for name, component, expected in (("three", "Magnitude", -1), ("three", "Y", 1), ("six", "Magnitude", -1),
                                          ("six", "5", 5)):
            pv.ColorBy(display, ("POINTS", name, component))
            display.RescaleTransferFunctionToDataRange(False, True)
            pv.Render(view)
            pictures[(name, component)] = P.grab(view)
            T.check(mapper.GetLastScalarComponent() == expected and mapper.GetNumberOfTetsDrawn() > 0,
                    "Color By %s %s: the mapper renders component %d (want %d), %d tets"
                    % (name, component, mapper.GetLastScalarComponent(), expected, mapper.GetNumberOfTetsDrawn()))
        T.check(not (pictures[("three", "Magnitude")] == pictures[("three", "Y")]).all(),
                "the component changes the picture")
        pv.Delete(view)

    def test_plugin_filter(self):
        T.check(self.CrackFreeTetrahedralize is not None, "the plugin's filter Crack-Free Tetrahedralize exists")

    def test_spx(self):
        # Against Bunyk, the reference and the baseline; then the options, which compare with those pictures.
        spx = pv.XMLUnstructuredGridReader(FileName=[T.data("SPX.vtu")])
        spx.PointArrayStatus = ["density"]
        mpvo, reference = compare("SPX", spx, "density", "ParaViewMPVOVolumeSPX.png")
        options("SPX", spx, "density", mpvo, reference)

    def test_hexa(self):
        hexa = pv.LegacyVTKReader(FileNames=[T.data("hexa.vtk")])
        tets = self.CrackFreeTetrahedralize(Input=hexa)
        tets.UpdatePipeline()
        cells = tets.GetDataInformation().GetNumberOfCells()
        T.check(cells >= 5 * 10648, "hexa: Crack-Free Tetrahedralize gave %d tets from 10,648 hexahedra" % cells)
        compare("Hexa", tets, "scalars")

    def test_hexa_native(self):
        # hexa.vtk straight into "MPVO Volume": the CPU backend (Auto under llvmpipe) walks the
        # hexahedra as they are, the picture is the native reference's; MPVOSplitCells splits.
        from uvr import scene
        from paraview import servermanager
        hexa = pv.LegacyVTKReader(FileNames=[T.data("hexa.vtk")])
        view = P.make_view(SIZE)
        bounds = P.bounds(hexa)
        P.set_standard_camera(view, bounds)
        display = P.show(hexa, view, "scalars", "MPVO Volume")
        mapper = display.SMProxy.GetClientSideObject().GetActiveRepresentation().GetActiveVolumeMapper()
        native = P.screenshot(view, os.path.join(OUT, "ParaViewMPVOHexaNative.png"))
        T.check(mapper.GetLastBackend() == mapper.CPU and mapper.GetLastRenderNative(),
                "hexa: the CPU backend walked the hexahedra as they are (backend %d, native %d)"
                % (mapper.GetLastBackend(), mapper.GetLastRenderNative()))
        T.check(mapper.GetNumberOfTetsDrawn() == 10648, "hexa: 10,648 cells drawn, none split (%d)"
                % mapper.GetNumberOfTetsDrawn())
        reference = reference_of(hexa, "scalars", bounds)
        value = scene.psnr(reference, native)
        T.figure("hexa: MPVO Volume, native cells vs the marched reference, PSNR", value, "dB")
        T.check(value >= 35.0, "hexa: the native picture matches the reference (%.1f dB >= 35)" % value)
        display.MPVOSplitCells = 1
        split = P.screenshot(view, os.path.join(OUT, "ParaViewMPVOHexaSplit.png"))
        T.check(mapper.GetSplitCells() and not mapper.GetLastRenderNative(),
                "hexa: MPVOSplitCells reaches the mapper, which then splits")
        T.figure("hexa: MPVO Volume, split vs the marched reference, PSNR", scene.psnr(reference, split), "dB")
        pv.Delete(view)


if __name__ == "__main__":
    T.main()
