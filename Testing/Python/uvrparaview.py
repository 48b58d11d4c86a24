"""Helpers of UVR's ParaView tests and timing script (pvpython / pvbatch only).

The standard scene of uvr.scene in a ParaView render view: colour ramp
(0.23,0.30,0.75) -> (0.87,0.87,0.87) -> (0.71,0.02,0.15) in RGB space, not discretized; two-point
opacity 0 -> 0.3 over the scalar range; ScalarOpacityUnitDistance = bounding-box diagonal / 50;
white background; the camera of uvr.scene.standard_camera (ResetCamera, Azimuth 30, Elevation 20).
paraview.simple is imported only by the functions that need it, so the image helpers (read_png,
coverage, psnr) also work in a plain /usr/bin/python3 that must not start MPI.
"""
import glob
import os
import sys

BINARY_DIR = os.environ.get("UVR_BINARY_DIR", os.path.join(os.path.dirname(__file__), "..", "..", "build-pv"))
# uvr's Python package, built against the VTK inside ParaView, so pvpython can import it.
sys.path.insert(0, os.path.join(BINARY_DIR, "python"))


def plugin_path():
    """The UVR plugin's .so: UVR_PARAVIEW_PLUGIN, else looked for in PV_PLUGIN_PATH and the build."""
    if os.environ.get("UVR_PARAVIEW_PLUGIN"):
        return os.environ["UVR_PARAVIEW_PLUGIN"]
    folders = [p for p in os.environ.get("PV_PLUGIN_PATH", "").split(os.pathsep) if p]
    folders += glob.glob(os.path.join(BINARY_DIR, "lib", "paraview-*", "plugins", "UVR"))
    for folder in folders:
        candidate = os.path.join(folder, "UVR.so")
        if os.path.exists(candidate):
            return candidate
    raise RuntimeError("UVR.so not found: set PV_PLUGIN_PATH or UVR_PARAVIEW_PLUGIN")


def load_plugin():
    """UVR's plugin: loaded already at start-up through PV_PLUGIN_PATH (on every pvbatch rank),
    else loaded now. Returns the constructor of its filter (CrackFreeTetrahedralize)."""
    from paraview import simple as pv
    if not hasattr(pv, "CrackFreeTetrahedralize"):
        pv.LoadPlugin(plugin_path(), remote=False)  # adds the filter to paraview.simple
    return pv.CrackFreeTetrahedralize


def make_view(size):
    from paraview import simple as pv
    view = pv.CreateView("RenderView")
    view.ViewSize = list(size)
    view.OrientationAxesVisibility = 0
    if hasattr(view, "UseColorPaletteForBackground"):
        view.UseColorPaletteForBackground = 0
    view.Background = [1.0, 1.0, 1.0]
    view.EnableRenderOnInteraction = 0
    return view


def point_range(source, array):
    source.UpdatePipeline()
    info = source.PointData[array]
    return info.GetRange(0)


def bounds(source):
    source.UpdatePipeline()
    return source.GetDataInformation().GetBounds()


def show(source, view, array, representation="MPVO Volume", mapper=None, value_range=None,
         unit_distance=None):
    """Shows `source` with the standard scene's transfer functions; returns the display."""
    from paraview import simple as pv
    from uvr import scene
    display = pv.Show(source, view)
    display.SetRepresentationType(representation)
    if mapper:
        if representation == "MPVO Volume":
            display.MPVOMapper = mapper
        else:
            display.SelectMapper = mapper
    pv.ColorBy(display, ("POINTS", array))
    lo, hi = value_range or point_range(source, array)
    lut = pv.GetColorTransferFunction(array)
    lut.AutomaticRescaleRangeMode = "Never"
    lut.ColorSpace = "RGB"
    lut.Discretize = 0
    lut.RGBPoints = [lo, 0.23, 0.30, 0.75, 0.5 * (lo + hi), 0.87, 0.87, 0.87, hi, 0.71, 0.02, 0.15]
    lut.ScalarRangeInitialized = 1
    pwf = pv.GetOpacityTransferFunction(array)
    pwf.Points = [lo, 0.0, 0.5, 0.0, hi, 0.3, 0.5, 0.0]
    pwf.ScalarRangeInitialized = 1
    display.ScalarOpacityFunction = pwf
    display.ScalarOpacityUnitDistance = unit_distance or scene.diagonal(bounds(source)) / 50.0
    display.SetScalarBarVisibility(view, False)
    return display


def set_standard_camera(view, source_bounds, azimuth=30.0, elevation=20.0):
    from uvr import scene
    camera = scene.standard_camera(source_bounds, azimuth, elevation)
    view.CameraPosition = list(camera.GetPosition())
    view.CameraFocalPoint = list(camera.GetFocalPoint())
    view.CameraViewUp = list(camera.GetViewUp())
    view.CameraViewAngle = camera.GetViewAngle()
    view.CameraParallelProjection = 0


def screenshot(view, path):
    """Renders and writes `path` (PNG, RGB); returns it as vtkImageData (rank 0 of pvbatch only)."""
    from paraview import simple as pv
    pv.Render(view)
    pv.SaveScreenshot(path, view, ImageResolution=list(view.ViewSize), TransparentBackground=0)
    return read_png(path)


def read_png(path):
    from vtkmodules.vtkIOImage import vtkPNGReader
    from vtkmodules.vtkImagingCore import vtkImageExtractComponents
    from vtkmodules.vtkCommonDataModel import vtkImageData
    reader = vtkPNGReader()
    reader.SetFileName(path)
    reader.Update()
    image = reader.GetOutput()
    if image.GetNumberOfScalarComponents() > 3:
        rgb = vtkImageExtractComponents()
        rgb.SetInputData(image)
        rgb.SetComponents(0, 1, 2)
        rgb.Update()
        image = rgb.GetOutput()
    result = vtkImageData()
    result.DeepCopy(image)
    return result


def grab(view):
    """The view's current picture as a numpy array of RGB rows, without rendering again (what an
    interactive render left on screen)."""
    from vtkmodules.util.numpy_support import vtk_to_numpy
    from vtkmodules.vtkRenderingCore import vtkWindowToImageFilter
    capture = vtkWindowToImageFilter()
    capture.SetInput(view.GetRenderWindow())
    capture.ShouldRerenderOff()
    capture.ReadFrontBufferOff()
    capture.SetInputBufferTypeToRGB()
    capture.Update()
    return vtk_to_numpy(capture.GetOutput().GetPointData().GetScalars()).copy()


def grabbed_psnr(still, image):
    """PSNR (dB) of a grabbed image against a grabbed still one, over the pixels the still one covers
    (not white)."""
    import numpy
    mask = (still != 255).any(axis=1)
    diff = still[mask].astype(float) - image[mask].astype(float)
    mse = numpy.mean(diff ** 2) / 255.0 ** 2 if mask.any() else 0.0
    return float("inf") if mse == 0 else 10 * numpy.log10(1.0 / mse)


def interact(view, mapper, frames=6):
    """Moves the camera through `frames` interactive renders (what a mouse drag does), each
    followed by a still render of the same camera; returns (the worst PSNR of an interactive
    render against its still render, the mapper's interactive times, its largest sample distance,
    the renderer's interactive times)."""
    from paraview import simple as pv
    start = list(view.CameraPosition)
    values, times, distances, renderer_times = [], [], [], []
    for k in range(frames):
        view.CameraPosition = [start[0], start[1] + 0.5 * k, start[2]]
        view.SMProxy.InteractiveRender()
        times.append(mapper.GetTimeToDraw())
        distances.append(mapper.GetLastImageSampleDistance())
        renderer_times.append(view.GetRenderer().GetLastRenderTimeInSeconds())
        moving = grab(view)
        pv.Render(view)
        values.append(grabbed_psnr(grab(view), moving))
    view.CameraPosition = start
    return min(values), times, max(distances), renderer_times


def coverage(*images, background=255, tolerance=2):
    """1 where any of the images differs from the (white) background by more than `tolerance`."""
    from vtkmodules.vtkCommonCore import vtkFloatArray
    count = images[0].GetNumberOfPoints()
    mask = vtkFloatArray()
    mask.SetName("Coverage")
    mask.SetNumberOfTuples(count)
    arrays = [image.GetPointData().GetScalars() for image in images]
    components = arrays[0].GetNumberOfComponents()
    for i in range(count):
        covered = any(abs(array.GetComponent(i, c) - background) > tolerance
                      for array in arrays for c in range(components))
        mask.SetValue(i, 1.0 if covered else 0.0)
    return mask


def psnr(a, b, mask=None):
    """PSNR (dB) over the pixels that either image covers (or over `mask`)."""
    from uvr import vtkVolumeImageComparison
    if mask is None:
        mask = coverage(a, b)
    return vtkVolumeImageComparison.ComputePSNR(a, b, mask), \
        vtkVolumeImageComparison.CountMaskedPixels(a, mask)


# The documented multi-rank pvbatch command. --disable-xdisplay-test: pvbatch otherwise probes the
# X display and an OpenGL context on every rank and AND-reduces the answer; a probe that fails on
# one rank (a transient GLX failure under Xvfb) turns remote rendering off, ParaView then renders
# on rank 0 alone, and rank 0 waits forever in the collective redistribution for ordered
# compositing (vtkDIYKdTreeUtilities::GenerateCuts) while rank 1 waits for RMIs: the hang.
MPI_ENV = {"OMPI_ALLOW_RUN_AS_ROOT": "1", "OMPI_ALLOW_RUN_AS_ROOT_CONFIRM": "1",
           "OMPI_MCA_rmaps_base_oversubscribe": "1",
           # containers often forbid the shared-memory transport's single-copy (CMA) transfers
           "OMPI_MCA_btl_vader_single_copy_mechanism": "none"}
PVBATCH_FLAGS = ["--force-offscreen-rendering", "--disable-xdisplay-test"]


def mpi_command(ranks, script, *args, mpiexec="mpiexec", pvbatch="pvbatch"):
    return [mpiexec, "--allow-run-as-root", "--oversubscribe", "-n", str(ranks), pvbatch] + \
        PVBATCH_FLAGS + [script] + list(args)


def run_mpi(command, env, timeout):
    """Runs an MPI job in its own process group: ("ok" | "abort" | "hang", exit status, output).
    A job still running after `timeout` seconds is a hang: its whole group is killed."""
    import signal
    import subprocess
    process = subprocess.Popen(command, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                               universal_newlines=True, start_new_session=True)
    try:
        output, _ = process.communicate(timeout=timeout)
    except subprocess.TimeoutExpired:
        os.killpg(process.pid, signal.SIGKILL)
        output, _ = process.communicate()
        return "hang", None, output
    return ("ok" if process.returncode == 0 else "abort"), process.returncode, output


def mapper_gets_cells_unsplit(display):
    """Whether the active volume mapper of a volume display was given cells other than tetrahedra
    (on this rank): "MPVO Volume" hands UVR's mapper the cells as they are."""
    active = display.SMProxy.GetClientSideObject().GetActiveRepresentation()
    mapper = active.GetActiveVolumeMapper() if active is not None else None
    grid = mapper.GetInput() if mapper is not None else None
    if grid is None:
        return False
    return any(grid.GetCellType(c) != 10 for c in range(min(grid.GetNumberOfCells(), 1000)))


def panel_groups(display):
    """The Properties panel's groups of a display: (label, exposed property names, the
    Representation values its visibility decorators name), as pqProxyWidget reads them."""
    proxy = display.SMProxy
    groups = []
    for i in range(proxy.GetNumberOfPropertyGroups()):
        group = proxy.GetPropertyGroup(i)
        names = [group.GetPropertyName(k) for k in range(group.GetNumberOfProperties())]
        values = []
        hints = group.GetHints()
        stack = [hints] if hints else []
        while stack:
            element = stack.pop()
            if element.GetName() == "PropertyWidgetDecorator" and element.GetAttribute("value"):
                values.append(element.GetAttribute("value"))
            stack.extend(element.GetNestedElement(k) for k in range(element.GetNumberOfNestedElements()))
        groups.append((group.GetXMLLabel(), names, values))
    return groups


def check_mpvo_panel(display, view, check):
    """Under "MPVO Volume" the panel shows the opacity map and unit distance (ParaView's own group
    shows them for "Volume" only), and the unit distance there changes the picture."""
    from paraview import simple as pv
    shown = [names for label, names, values in panel_groups(display) if "MPVO Volume" in values]
    flat = [name for names in shown for name in names]
    for name in ("MPVOScalarOpacityFunction", "MPVOScalarOpacityUnitDistance", "MPVOBlendMode", "MPVOBackend",
                 "MPVOMapper", "MPVOSplitCells"):
        check(name in flat, "the panel shows %s under MPVO Volume" % name)
    unit = display.MPVOScalarOpacityUnitDistance
    pv.Render(view)
    before = grab(view).astype(float)
    display.MPVOScalarOpacityUnitDistance = unit / 5.0
    pv.Render(view)
    after = grab(view).astype(float)
    display.MPVOScalarOpacityUnitDistance = unit
    check(abs(after - before).mean() > 1.0, "the panel's unit distance changes the picture (mean change %.2f)"
          % abs(after - before).mean())

