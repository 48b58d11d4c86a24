"""uvr-render: render an unstructured volume file to a PNG.

With no FILE it renders UVR's bundled default dataset (the tornado). Prints the
time it took. Unusable input gives a one-line error and exit status 1.
"""
import argparse
import os
import sys
import time


def parse(argv):
    parser = argparse.ArgumentParser(
        prog="uvr-render", description="Render an unstructured volume (tetrahedral, hexahedral or mixed) to PNG.")
    parser.add_argument("file", nargs="?", help="input: .vtu .pvtu .vtk .ex2/.exo PLOT3D *xyz.bin .inp; "
                        "default: the bundled tornado")
    parser.add_argument("--array", help="scalar array to render (point data first, then cell data)")
    parser.add_argument("--mapper", default="uvr",
                        help="uvr (the default: UVR's mapper, vtkMPVOProjectedTetrahedraMapper, in a render "
                             "window when there is an X display, with its automatic backend; without a display "
                             "its CPU backend, the cell walk, renders the same picture), uvr-gl (the mapper's "
                             "OpenGL projected tetrahedra), uvr-gl-st (the same, Shirley-Tuchman projection), "
                             "cellwalk (UVR's exact CPU ray caster; no display needed), "
                             "reference (UVR's marched reference: exact, slow, no display needed), "
                             "pt, raycast, zsweep (VTK's own mappers; need an X display)")
    parser.add_argument("--size", nargs=2, type=int, default=(256, 256), metavar=("W", "H"))
    parser.add_argument("--azimuth", type=float, default=30.0)
    parser.add_argument("--elevation", type=float, default=20.0)
    parser.add_argument("--parallel", action="store_true", help="parallel projection")
    parser.add_argument("--opacity", default="two-point", choices=("uniform", "two-point", "five-point"),
                        help="standard opacity function over the array's range")
    parser.add_argument("--range", nargs=2, type=float, metavar=("LO", "HI"),
                        help="transfer-function range (default: the array's range)")
    parser.add_argument("--color", default="ramp", choices=("ramp", "red"))
    parser.add_argument("--unit-distance", type=float,
                        help="ScalarOpacityUnitDistance (default: bounding-box diagonal / 50)")
    parser.add_argument("--blend", default="composite",
                        choices=("composite", "maximum", "minimum", "average", "additive", "absorption"),
                        help="blend mode: composite (emission and absorption), maximum / minimum intensity "
                             "projection, average intensity, additive, absorption (attenuation only, "
                             "X-ray-like); the UVR mappers and the CPU renderers")
    parser.add_argument("--average-range", nargs=2, type=float, metavar=("LO", "HI"),
                        help="--blend average: count only the scalars in [LO, HI]")
    parser.add_argument("--shade", action="store_true",
                        help="lighting (ambient 0.3, diffuse 0.7, specular 0.3, power 20; a headlight), exact on tets")
    parser.add_argument("--time-step", type=int, default=None, metavar="K",
                        help="for a file with time steps (Exodus): render step K (0 = the first)")
    parser.add_argument("--split-cells", action="store_true",
                        help="split hexahedra, wedges and pyramids into tetrahedra (UVR's renderers "
                             "otherwise take them as they are, with their own interpolation; VTK's "
                             "mappers always need the split)")
    parser.add_argument("--quiet", action="store_true", help="no progress bar")
    parser.add_argument("--steps", type=int, default=1000, help="reference: steps per bounding-box diagonal")
    parser.add_argument("--resolution", type=int, default=6, help="tornado: cubes along each axis")
    parser.add_argument("--merge-points", action="store_true",
                        help="merge coincident points before splitting into tets (closes duplicated seams)")
    parser.add_argument("--verify", action="store_true",
                        help="print the tetrahedral mesh check (cracks, overlaps, orientation, volume)")
    parser.add_argument("-o", "--output", default="uvr-render.png")
    return parser.parse_args(argv)


MAPPERS = ("uvr", "uvr-gl", "uvr-gl-st", "cellwalk", "reference", "pt", "raycast", "zsweep")
CPU_MAPPERS = ("cellwalk", "reference")


def fail(message):
    print("uvr-render: error: %s" % message, file=sys.stderr)
    return 1


class ProgressBar:
    """A bar on stderr for a renderer's ProgressEvent, drawn once a render has taken a second; off
    when stderr is not a terminal or with --quiet."""

    def __init__(self, enabled):
        self.enabled = enabled and sys.stderr.isatty()
        self.start = time.perf_counter()
        self.drawn = False

    def watch(self, obj):
        if not self.enabled:
            return
        from vtkmodules.vtkCommonCore import vtkCommand
        obj.AddObserver(vtkCommand.ProgressEvent, self.progress)
        obj.AddObserver(vtkCommand.EndEvent, lambda *unused: self.done())

    def progress(self, caller, event):
        if time.perf_counter() - self.start < 1.0:
            return
        fraction = caller.GetProgress()
        filled = int(40 * fraction)
        sys.stderr.write("\ruvr-render: [%s%s] %3d%%" % ("#" * filled, "." * (40 - filled), 100 * fraction))
        sys.stderr.flush()
        self.drawn = True

    def done(self):
        if self.drawn:
            sys.stderr.write("\n")
            sys.stderr.flush()
            self.drawn = False


def writable(path):
    """Whether the PNG can be written there, checked before the render (an error after a long render is
    wasted time)."""
    folder = os.path.dirname(os.path.abspath(path))
    return os.path.isdir(folder) and os.access(folder, os.W_OK) and \
        (not os.path.exists(path) or (os.path.isfile(path) and os.access(path, os.W_OK)))


def main(argv=None):
    try:
        return run(argv)
    except Exception as error:  # anything a renderer raises: still one line, no traceback
        return fail("%s: %s" % (type(error).__name__, error))


def run(argv=None):
    args = parse(sys.argv[1:] if argv is None else argv)
    from vtkmodules.vtkCommonCore import vtkObject
    import uvr
    from uvr import data, scene

    if args.mapper not in MAPPERS:
        return fail("unknown mapper '%s' (one of %s)" % (args.mapper, ", ".join(MAPPERS)))
    if min(args.size) < 1 or max(args.size) > 16384:
        return fail("--size must be between 1 and 16384")
    if not writable(args.output):
        return fail("cannot write %s (no such folder, or not writable)" % args.output)
    start = time.perf_counter()
    if args.file:
        vtkObject.GlobalWarningDisplayOff()  # our one-line error says what went wrong
        original = []
        try:
            # UVR's renderers take voxels, hexahedra, wedges and pyramids as they are (and split
            # them themselves where they must: the OpenGL backend, shading); VTK's mappers and
            # --verify need tetrahedra.
            native = args.mapper in ("uvr", "cellwalk", "reference") and not args.split_cells and \
                not args.verify
            grid, name, association = data.load(args.file, args.array, args.merge_points, original,
                                                time_step=args.time_step, split=not native)
        except data.LoadError as error:
            return fail(str(error))
        except Exception as error:  # a reader's own failure: still one line, no traceback
            return fail("%s: could not be read (%s: %s)" % (args.file, type(error).__name__, error))
        finally:
            vtkObject.GlobalWarningDisplayOn()
        label = args.file
        if args.verify:
            print("uvr-render: %s" % data.verify_report(grid, original[0]))
    else:
        source = uvr.vtkTornadoSource()
        source.SetResolution(args.resolution)
        source.Update()
        grid = source.GetOutput()
        try:
            name, association = data.pick_array(grid, args.array)
        except data.LoadError as error:
            return fail(str(error))
        label = "tornado (%d tets)" % grid.GetNumberOfCells()
        if args.verify:
            print("uvr-render: %s" % data.verify_report(grid))
    loaded = time.perf_counter()

    value_range = tuple(args.range) if args.range else scene.scalar_range(grid, name)
    unit = args.unit_distance or scene.diagonal(grid.GetBounds()) / 50.0
    prop = scene.make_property(value_range, args.opacity, args.color, unit)
    if args.shade:
        prop.ShadeOn()
        prop.SetAmbient(0.3)
        prop.SetDiffuse(0.7)
        prop.SetSpecular(0.3)
        prop.SetSpecularPower(20.0)
    camera = scene.standard_camera(grid.GetBounds(), args.azimuth, args.elevation, args.parallel)
    size = tuple(args.size)

    mapper_name = args.mapper
    if args.blend != "composite" and mapper_name in ("pt", "raycast", "zsweep"):
        return fail("--blend %s: VTK's %s mapper draws composite blending only; use --mapper uvr, "
                    "cellwalk or reference" % (args.blend, mapper_name))
    if args.average_range and args.blend != "average":
        return fail("--average-range goes with --blend average")
    blend = {"blend": args.blend, "average_range": tuple(args.average_range) if args.average_range else None}
    if mapper_name == "uvr" and (not os.environ.get("DISPLAY") or association == "cell"):
        # The mapper's own CPU backend, without a render window (and the one that takes cell data).
        mapper_name = "cellwalk"
    if args.shade and mapper_name in ("pt", "raycast", "zsweep"):
        return fail("--shade: VTK's %s mapper does not shade; use --mapper uvr, cellwalk or reference" % mapper_name)
    bar = ProgressBar(not args.quiet)
    if mapper_name == "reference":
        image = scene.reference(grid, prop, camera, size, args.steps, array=name, observe=bar.watch, **blend)
    elif mapper_name == "cellwalk":
        image = scene.cellwalk(grid, prop, camera, size, array=name, observe=bar.watch, **blend)[0]
    else:
        if not os.environ.get("DISPLAY"):
            return fail("--mapper %s draws with OpenGL and needs an X display (run it under xvfb-run, "
                        "or use --mapper cellwalk)" % args.mapper)
        mapper = scene.make_mapper(mapper_name)
        if hasattr(mapper, "SetAverageIPScalarRange"):  # UVR's mapper
            mapper.SetBlendMode(scene.BLEND_MODES[args.blend])
            if args.average_range:
                mapper.SetAverageIPScalarRange(*args.average_range)
        window = scene.Window(grid, mapper, prop, size, array=name, association=association)
        window.render(camera)
        image = window.image()
        window.close()
    rendered = time.perf_counter()
    scene.write_png(image, args.output)
    print("uvr-render: %s, array '%s' (%s data), %d cells, mapper %s, blend %s, %dx%d: load %.2f s, render %.2f s -> %s"
          % (label, name, association, grid.GetNumberOfCells(), mapper_name, args.blend, size[0], size[1],
             loaded - start, rendered - loaded, os.path.abspath(args.output)))
    return 0


if __name__ == "__main__":
    sys.exit(main())
