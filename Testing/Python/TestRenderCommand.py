"""uvr-render on every file in Testing/Data and on broken input.

Every dataset must give a PNG (exit 0); every broken input a single line
"uvr-render: error: ..." on stderr, exit status 1, and no traceback. The
table printed at the end is the list quoted in the closing notes.
"""
import os
import subprocess
import tempfile

import uvrtesting as T
import uvr
from vtkmodules.vtkCommonDataModel import vtkUnstructuredGrid
from vtkmodules.vtkFiltersSources import vtkSphereSource
from vtkmodules.vtkIOLegacy import vtkPolyDataWriter
from vtkmodules.vtkIOXML import vtkXMLUnstructuredGridWriter

BIN = os.path.join(os.environ["UVR_BINARY_DIR"], "bin", "uvr-render")
OUT = os.environ.get("UVR_TEST_OUTPUT", tempfile.mkdtemp())
env = dict(os.environ)
env.pop("DISPLAY", None)  # the default renderer needs no display


def run(*args):
    return subprocess.run([BIN] + list(args), capture_output=True, text=True, env=env, timeout=900)


def datasets():
    names = sorted(f for f in os.listdir(T.DATA)
                   if f.endswith((".vtu", ".vtk", ".ex2", ".exo", "xyz.bin", ".pvtu")))
    names.append(os.path.join("blood_vessels", "T0000000500.pvtu"))
    names += sorted(os.path.join("Stress", f) for f in os.listdir(T.data("Stress")) if f.endswith(".vtu"))
    return names


# These two files hold no data array at all: the right answer is the clear error.
NO_ARRAYS = ("mesh_fs8.exo", "polyhedron2pieces.vtu")


def write_time_steps(source, path, steps):
    """An Exodus file of `steps` steps: the source's nodal Temp times 1, 2, ... (a temporal filter
    in front of vtkExodusIIWriter, which takes the Exodus reader's block structure as it is)."""
    from vtkmodules.util.numpy_support import numpy_to_vtk, vtk_to_numpy
    from vtkmodules.util.vtkAlgorithm import VTKPythonAlgorithmBase
    from vtkmodules.vtkCommonDataModel import vtkMultiBlockDataSet
    from vtkmodules.vtkCommonExecutionModel import vtkStreamingDemandDrivenPipeline as SDDP
    from vtkmodules.vtkIOExodus import vtkExodusIIReader, vtkExodusIIWriter

    class ScaledSteps(VTKPythonAlgorithmBase):
        def __init__(self):
            super().__init__(nInputPorts=1, inputType="vtkMultiBlockDataSet", nOutputPorts=1,
                             outputType="vtkMultiBlockDataSet")

        def RequestInformation(self, request, inInfo, outInfo):
            info = outInfo.GetInformationObject(0)
            info.Set(SDDP.TIME_STEPS(), [float(k) for k in range(steps)], steps)
            info.Set(SDDP.TIME_RANGE(), [0.0, float(steps - 1)], 2)
            return 1

        def RequestData(self, request, inInfo, outInfo):
            info = outInfo.GetInformationObject(0)
            t = info.Get(SDDP.UPDATE_TIME_STEP()) if info.Has(SDDP.UPDATE_TIME_STEP()) else 0.0
            out = vtkMultiBlockDataSet.GetData(outInfo)
            out.DeepCopy(vtkMultiBlockDataSet.GetData(inInfo[0]))
            it = out.NewIterator()
            it.InitTraversal()
            while not it.IsDoneWithTraversal():
                points = it.GetCurrentDataObject().GetPointData()
                scaled = numpy_to_vtk(vtk_to_numpy(points.GetArray("Temp")) * (1.0 + t), deep=1)
                scaled.SetName("Temp")
                points.AddArray(scaled)
                it.GoToNextItem()
            out.GetInformation().Set(out.DATA_TIME_STEP(), t)
            return 1

    reader = vtkExodusIIReader()
    reader.SetFileName(source)
    reader.UpdateInformation()
    reader.SetAllArrayStatus(reader.NODAL, 1)
    scaled = ScaledSteps()
    scaled.SetInputConnection(reader.GetOutputPort())
    writer = vtkExodusIIWriter()
    writer.SetFileName(path)
    writer.SetInputConnection(scaled.GetOutputPort())
    writer.WriteAllTimeStepsOn()
    writer.Write()


def write_broken_inputs(scratch):
    """The broken files test_broken_input feeds uvr-render: (empty .vtu, surface .vtk, no scalars .vtu, text)."""
    empty_vtu = os.path.join(scratch, "empty.vtu")
    surface_vtk = os.path.join(scratch, "surface.vtk")
    noscalar_vtu = os.path.join(scratch, "noscalars.vtu")
    text_file = os.path.join(scratch, "notes.vtu")
    with open(text_file, "w") as stream:
        stream.write("this is not VTK XML\n")
    writer = vtkXMLUnstructuredGridWriter()
    writer.SetInputData(vtkUnstructuredGrid())
    writer.SetFileName(empty_vtu)
    writer.Write()
    sphere = vtkSphereSource()
    legacy = vtkPolyDataWriter()
    legacy.SetInputConnection(sphere.GetOutputPort())
    legacy.SetFileName(surface_vtk)
    legacy.Write()
    tornado = uvr.vtkTornadoSource()
    tornado.Update()
    bare = vtkUnstructuredGrid()
    bare.CopyStructure(tornado.GetOutput())
    writer.SetInputData(bare)
    writer.SetFileName(noscalar_vtu)
    writer.Write()
    return empty_vtu, surface_vtk, noscalar_vtu, text_file


class TestRenderCommand(T.TestCase):
    @classmethod
    def setUpClass(cls):
        # The table's rows, by case, printed in this order whichever cases ran.
        cls.rows = {"datasets": [], "broken input": []}

    @classmethod
    def tearDownClass(cls):
        print("\nuvr-render on each input:")
        for name, outcome, message in cls.rows["datasets"] + cls.rows["broken input"]:
            print("  %-42s %-6s %s" % (name, outcome, message[0] if message else ""))

    def test_every_dataset(self):
        for name in datasets():
            png = os.path.join(OUT, "render-" + os.path.basename(name).replace(".", "_") + ".png")
            if os.path.exists(png):
                os.remove(png)
            result = run(T.data(name), "--size", "48", "48", "-o", png)
            ok = result.returncode == 0 and os.path.getsize(png) > 100 if os.path.exists(png) else False
            self.rows["datasets"].append((name, "PNG" if ok else "error",
                                          (result.stdout + result.stderr).strip().splitlines()[-1:]))
            if name in NO_ARRAYS:
                lines = result.stderr.strip().splitlines()
                T.check(result.returncode == 1 and len(lines) == 1 and "no scalar array" in lines[0],
                        "%s (no data arrays): one clear error line (got %r)" % (name, lines))
            else:
                T.check(ok, "%s renders to a PNG" % name)

    def test_no_file_renders_the_tornado(self):
        result = run("--size", "32", "32", "-o", os.path.join(OUT, "render-tornado.png"))
        T.check(result.returncode == 0 and os.path.exists(os.path.join(OUT, "render-tornado.png")),
                "no FILE renders the bundled tornado")
        T.check("render" in result.stdout and " s" in result.stdout, "it prints the time it took")

    def test_blend(self):
        # --blend reaches the renderer: the picture changes with the mode, and matches the caster's own.
        from uvr import data, scene
        scratch = tempfile.mkdtemp()
        grid, name, _ = data.load(T.data("SPX.vtu"))
        images = {}
        for blend in ("composite", "maximum", "absorption"):
            png = os.path.join(scratch, "%s.png" % blend)
            result = run(T.data("SPX.vtu"), "--blend", blend, "--size", "96", "96", "-o", png)
            T.check(result.returncode == 0 and ("blend %s" % blend) in result.stdout,
                    "--blend %s renders (%s)" % (blend, (result.stdout + result.stderr).strip()[-160:]))
            images[blend] = read_png(png)
        for blend in ("maximum", "absorption"):
            value = scene.psnr(images["composite"], images[blend], covered=False)
            T.check(value < 30.0, "--blend %s changes the picture (%.1f dB against composite)" % (blend, value))
        prop = scene.make_property(scene.scalar_range(grid, name), "two-point", "ramp",
                                   scene.diagonal(grid.GetBounds()) / 50.0)
        walk = scene.cellwalk(grid, prop, scene.standard_camera(grid.GetBounds()), (96, 96), array=name,
                              blend="maximum")[0]
        from vtkmodules.util.numpy_support import numpy_to_vtk, vtk_to_numpy
        shown = numpy_to_vtk((vtk_to_numpy(walk.GetPointData().GetArray("Alpha")) > 0).astype("float32"))
        value = uvr.vtkVolumeImageComparison.ComputePSNR(walk, images["maximum"], shown)
        T.check(value >= 45.0, "--blend maximum is the caster's MIP (%.1f dB >= 45, 8-bit PNG)" % value)

    def test_shade_and_time_step(self):
        from uvr import data, scene
        scratch = tempfile.mkdtemp()
        plain, lit = os.path.join(scratch, "plain.png"), os.path.join(scratch, "lit.png")
        run(T.data("SPX.vtu"), "--size", "96", "96", "-o", plain)
        result = run(T.data("SPX.vtu"), "--shade", "--size", "96", "96", "-o", lit)
        T.check(result.returncode == 0, "--shade renders (%s)" % result.stderr.strip()[-160:])
        value = scene.psnr(read_png(plain), read_png(lit), covered=False)
        T.check(value < 35.0, "--shade lights the volume (%.1f dB against the unlit picture)" % value)
        grid, name, _ = data.load(T.data("SPX.vtu"))
        prop = scene.make_property(scene.scalar_range(grid, name), "two-point", "ramp",
                                   scene.diagonal(grid.GetBounds()) / 50.0)
        prop.ShadeOn()
        prop.SetAmbient(0.3)
        prop.SetDiffuse(0.7)
        prop.SetSpecular(0.3)
        prop.SetSpecularPower(20.0)
        walk = scene.cellwalk(grid, prop, scene.standard_camera(grid.GetBounds()), (96, 96), array=name)[0]
        value = scene.psnr(walk, read_png(lit), covered=False)
        T.check(value >= 45.0, "--shade is the caster's shading (%.1f dB >= 45, 8-bit PNG)" % value)
        step = os.path.join(scratch, "step.png")
        result = run(T.data("disk_out_ref.ex2"), "--time-step", "0", "--size", "64", "64", "-o", step)
        T.check(result.returncode == 0 and os.path.exists(step), "--time-step 0 of an Exodus file renders (%s)"
                % result.stderr.strip()[-160:])

    def test_native_cells(self):
        # Hexahedra go to UVR's renderers as they are (the printed cell count is the file's), and
        # --split-cells splits them; each picture is the caster's of that mesh.
        from uvr import data, scene
        scratch = tempfile.mkdtemp()
        for split in (False, True):
            png = os.path.join(scratch, "combustor%d.png" % split)
            result = run(T.data("combxyz.bin"), "--mapper", "cellwalk", "--size", "96", "96", "-o", png,
                         *(["--split-cells"] if split else []))
            T.check(result.returncode == 0, "combustor, split %s: renders (%s)" % (split, result.stderr.strip()[-160:]))
            grid, name, _ = data.load(T.data("combxyz.bin"), split=split)
            cells = grid.GetNumberOfCells()
            T.check(split == (cells > 43008) and (" %d cells" % cells) in result.stdout,
                    "combustor, split %s: %d cells rendered (%s)" % (split, cells, result.stdout.strip()))
            prop = scene.make_property(scene.scalar_range(grid, name), "two-point", "ramp",
                                       scene.diagonal(grid.GetBounds()) / 50.0)
            walk = scene.cellwalk(grid, prop, scene.standard_camera(grid.GetBounds()), (96, 96), array=name)[0]
            value = scene.psnr(walk, read_png(png), covered=False)
            T.check(value >= 45.0, "combustor, split %s: the caster's picture of that mesh (%.1f dB >= 45)"
                    % (split, value))

    def test_time_steps(self):
        # An Exodus file of three steps (disk_out_ref's Temp times 1, 2 and 3, written here by VTK's
        # writer): each step loads its own values, and --time-step K renders step K (the caster's
        # picture of that step, not step 0's), over a fixed --range so that the steps look different.
        from uvr import data, scene
        from vtkmodules.util.numpy_support import vtk_to_numpy
        scratch = tempfile.mkdtemp()
        path = os.path.join(scratch, "steps.ex2")
        write_time_steps(T.data("disk_out_ref.ex2"), path, 3)
        temps = [vtk_to_numpy(data.load(path, array="Temp", time_step=k)[0].GetPointData().GetArray("Temp"))
                 for k in range(3)]
        T.check(all(abs(temps[k] - (k + 1) * temps[0]).max() <= 1e-3 * abs(temps[0]).max() for k in range(3)),
                "each of the three steps loads its own values (Temp times 1, 2, 3)")
        lo, hi = float(temps[0].min()), float(3 * temps[0].max())
        pictures = []
        for k in range(3):
            png = os.path.join(scratch, "step%d.png" % k)
            result = run(path, "--array", "Temp", "--time-step", str(k), "--range", str(lo), str(hi),
                         "--size", "96", "96", "-o", png)
            T.check(result.returncode == 0 and os.path.exists(png), "--time-step %d renders (%s)"
                    % (k, result.stderr.strip()[-160:]))
            pictures.append(read_png(png))
        grid, name, _ = data.load(path, array="Temp", time_step=2, split=False)
        prop = scene.make_property((lo, hi), "two-point", "ramp", scene.diagonal(grid.GetBounds()) / 50.0)
        walk = scene.cellwalk(grid, prop, scene.standard_camera(grid.GetBounds()), (96, 96), array=name)[0]
        value = scene.psnr(walk, pictures[2], covered=False)
        T.check(value >= 45.0, "--time-step 2 is the caster's picture of step 2 (%.1f dB >= 45, 8-bit PNG)" % value)
        value = scene.psnr(pictures[0], pictures[2], covered=False)
        T.check(value < 35.0, "step 2's picture is not step 0's (%.1f dB < 35)" % value)
        result = run(path, "--time-step", "3", "-o", os.path.join(scratch, "none.png"))
        T.check(result.returncode == 1 and "time step 3 does not exist (the file has 3: 0 to 2)" in result.stderr,
                "--time-step 3 of a three-step file: a one-line error (%s)" % result.stderr.strip())

    def test_progress_bar(self):
        # A render over a second draws a bar on a terminal's stderr, ending at 100%; none with --quiet
        # or when stderr is not a terminal.
        import pty
        scratch = tempfile.mkdtemp()
        args = [T.data("SPX.vtu"), "--mapper", "reference", "--size", "192", "192", "-o",
                os.path.join(scratch, "slow.png")]
        for quiet in (False, True):
            leader, follower = pty.openpty()
            process = subprocess.Popen([BIN] + args + (["--quiet"] if quiet else []), stdout=subprocess.DEVNULL,
                                       stderr=follower, env=env)
            os.close(follower)
            chunks = []
            while True:
                try:
                    chunk = os.read(leader, 4096)
                except OSError:
                    break
                if not chunk:
                    break
                chunks.append(chunk)
            process.wait(timeout=600)
            os.close(leader)
            text = b"".join(chunks).decode(errors="replace")
            if quiet:
                T.check("[" not in text, "--quiet: no bar (%r)" % text[-80:])
            else:
                T.check(process.returncode == 0 and "100%" in text and "#" * 40 in text,
                        "on a terminal a slow render draws a bar to 100%% (%r)" % text[-80:])
        result = run(*args)
        T.check("%" not in result.stderr, "stderr not a terminal: no bar (%r)" % result.stderr[-80:])

    def test_broken_input(self):
        scratch = tempfile.mkdtemp()
        empty_vtu, surface_vtk, noscalar_vtu, text_file = write_broken_inputs(scratch)
        bad = [("missing file", [os.path.join(scratch, "nothing.vtu")], "no such file"),
               ("unknown format", [T.data("PROVENANCE.md")], "unknown format"),
               ("unreadable file", [text_file], "not a readable"),
               ("no cells", [empty_vtu], "no cells"),
               ("no 3D cells", [surface_vtk], "no 3D"),
               ("no scalar array", [noscalar_vtu], "no scalar array"),
               ("array that does not exist", [T.data("SPX.vtu"), "--array", "pressure"], "no array named 'pressure'"),
               ("unknown mapper", [T.data("SPX.vtu"), "--mapper", "magic"], "mapper"),
               ("blend mode VTK's mapper lacks", [T.data("SPX.vtu"), "--mapper", "pt", "--blend", "maximum"],
                "composite blending only"),
               ("average range without average", [T.data("SPX.vtu"), "--average-range", "0", "1"],
                "--average-range goes with --blend average"),
               ("time step of a file without time", [T.data("SPX.vtu"), "--time-step", "2"], "has no time steps"),
               ("time step that does not exist", [T.data("disk_out_ref.ex2"), "--time-step", "3"],
                "time step 3 does not exist"),
               ("shading with VTK's mapper", [T.data("SPX.vtu"), "--mapper", "raycast", "--shade"], "does not shade")]
        unwritable = ("unwritable output", [T.data("SPX.vtu"), "-o", os.path.join(scratch, "no", "such", "x.png")],
                      "cannot write")
        for label, args, words in bad + [unwritable]:
            if "-o" not in args:
                args = args + ["-o", os.path.join(scratch, "bad.png")]
            result = run(*args)
            lines = [line for line in result.stderr.strip().splitlines() if line.strip()]
            T.check(result.returncode == 1, "%s: exit status 1 (got %d)" % (label, result.returncode))
            T.check(len(lines) == 1 and lines[0].startswith("uvr-render: error:") and words in lines[0],
                    "%s: one clear line naming '%s' (got %r)" % (label, words, lines))
            T.check("Traceback" not in result.stderr, "%s: no traceback" % label)
            self.rows["broken input"].append((label, "error", lines[:1]))


def read_png(path):
    from vtkmodules.vtkIOImage import vtkPNGReader
    reader = vtkPNGReader()
    reader.SetFileName(path)
    reader.Update()
    return reader.GetOutput()


if __name__ == "__main__":
    T.main()
