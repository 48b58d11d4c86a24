"""uvr-bench: UVR's mappers beside VTK's, one process, identical scene, one table.

For each dataset: every mapper renders the same transfer function (the standard
two-point ramp unless --opacity says otherwise) at the same window size from
--views camera positions (azimuth 30 + k 360/views, elevation 20). Columns:
first-frame seconds (includes each mapper's set-up), median seconds over the
views, median seconds in a 16 x 16 window (where fill costs nothing: the
CPU-side cost per frame of the OpenGL mappers; under a software OpenGL it
still holds the geometry stage, which llvmpipe runs on the CPU), for UVR's
mapper the part of that which is its own work (sort, filter, upload: its
SortTime + DrawTime - SubmitTime, what the frame costs the CPU when a GPU runs
the draw calls), and PSNR over the covered
pixels at --reference-size against UVR's marched reference and against VTK's
ray caster, and against VTK's ray caster at the full window size in the first
view (covered pixels: where UVR's exact cell walk has any opacity). uvr-gl-st
is the OpenGL backend with ProjectionMethod SHIRLEY_TUCHMAN. The
-avg mappers are UVR's mapper in its Averaged integration mode (the classic
thick-vertex model), beside the Exact default. The machine is noisy: compare
ratios within one run.
"""
import argparse
import os
import platform
import statistics
import sys
import time

from uvr.tools import default_data_dir


def parse(argv):
    parser = argparse.ArgumentParser(prog="uvr-bench", description=__doc__.split("\n\n")[0])
    parser.add_argument("--datasets", nargs="+", default=["spx", "bluntfin", "combustor", "wavelet60"],
                        help="spx, bluntfin, combustor, tornado, tornadoN, waveletN (N^3 cells: 60 gives 1.08M "
                             "tets), all (every dataset file in Testing/Data), or file paths")
    parser.add_argument("--mappers", nargs="+", default=None,
                        help="pt raycast zsweep cellwalk uvr uvr-gl uvr-gl-st uvr-avg uvr-gl-avg (default: all available; "
                             "zsweep only below "
                             "50k tets: it takes minutes a frame above). uvr is UVR's mapper with its automatic "
                             "backend (the CPU cell walk under a software OpenGL), uvr-gl forces its OpenGL "
                             "projected tetrahedra (back faces, planes per fragment), uvr-gl-st the same with "
                             "Shirley-Tuchman classification")
    parser.add_argument("--size", type=int, default=512)
    parser.add_argument("--views", type=int, default=5)
    parser.add_argument("--reference-size", type=int, default=128)
    parser.add_argument("--no-psnr", action="store_true", help="skip the fidelity columns")
    parser.add_argument("--blends", nargs="+", default=["composite"],
                        choices=("composite", "maximum", "minimum", "average", "additive", "absorption"),
                        help="blend modes to time: each beside composite in the same run (the modes other than "
                             "composite on UVR's mappers and cellwalk only)")
    parser.add_argument("--opacity", default="two-point", choices=("uniform", "two-point", "five-point"))
    parser.add_argument("--data", default=default_data_dir(),
                        help="folder of UVR's datasets (default: $UVR_DATA, which the launchers set to the source tree's Testing/Data)")
    return parser.parse_args(argv)


def load_dataset(key, data_dir):
    import uvr
    from uvr import data, scene
    named = {"spx": "SPX.vtu", "bluntfin": "bluntfinxyz.bin", "combustor": "combxyz.bin"}
    if key in named:
        grid, name, association = data.load(os.path.join(data_dir, named[key]))
        return key, grid, name, association
    if key.startswith("wavelet"):
        n = int(key[len("wavelet"):] or 60)
        return key, scene.wavelet(n), "RTData", "point"
    if key.startswith("tornado"):
        source = uvr.vtkTornadoSource()
        source.SetResolution(int(key[len("tornado"):] or 6))
        source.Update()
        return key, source.GetOutput(), "VelocityMagnitude", "point"
    grid, name, association = data.load(key)
    return os.path.basename(key), grid, name, association


def expand(keys, data_dir):
    result = []
    for key in keys:
        if key == "all":
            result += sorted(os.path.join(data_dir, f) for f in os.listdir(data_dir)
                             if f.endswith((".vtu", ".vtk", ".ex2", ".exo", "xyz.bin")))
        else:
            result.append(key)
    return result


class CPURenderer:
    """The cell-walk ray caster behind the same interface as scene.Window."""

    def __init__(self, grid, prop, size, name, blend="composite"):
        import uvr
        from uvr import scene
        self.caster = uvr.vtkCellWalkRayCaster()
        self.caster.SetBlendMode(scene.BLEND_MODES[blend])
        self.caster.SetInputData(grid)
        self.caster.SetVolumeProperty(prop)
        self.caster.SetSize(size, size)
        self.caster.SetArrayName(name)

    def render(self, camera):
        self.caster.SetCamera(camera)
        start = time.perf_counter()
        if not self.caster.Render():
            raise RuntimeError("cell walk failed")
        return time.perf_counter() - start

    def image(self):
        return self.caster.GetOutput()

    def close(self):
        pass


def make(mapper, grid, prop, size, name, association, blend="composite"):
    from uvr import scene
    if mapper == "cellwalk":
        return CPURenderer(grid, prop, size, name, blend)
    vtk_mapper = scene.make_mapper(mapper)
    if blend != "composite":
        vtk_mapper.SetBlendMode(scene.BLEND_MODES[blend])
    return scene.Window(grid, vtk_mapper, prop, (size, size), array=name, association=association)


def gl_info():
    try:
        from vtkmodules.vtkRenderingCore import vtkRenderWindow
        window = vtkRenderWindow()
        window.SetOffScreenRendering(1)
        window.SetSize(8, 8)
        window.Render()
        info = window.ReportCapabilities().splitlines()
        window.Finalize()
        return "; ".join(line.split("string:", 1)[1].strip() for line in info
                         if line.startswith(("OpenGL renderer string", "OpenGL version string")))
    except Exception as error:  # the table is still useful without it
        return "unknown (%s)" % error


def main(argv=None):
    args = parse(sys.argv[1:] if argv is None else argv)
    from vtkmodules.vtkCommonCore import vtkObject
    import uvr
    from uvr import scene
    vtkObject.GlobalWarningDisplayOff()
    available = ["pt", "raycast", "zsweep", "cellwalk"]
    if hasattr(uvr, "vtkMPVOProjectedTetrahedraMapper"):
        available += list(scene.UVR_MAPPERS)
    mappers = args.mappers or available
    for mapper in mappers:
        if mapper not in available:
            print("uvr-bench: error: mapper '%s' not available (have: %s)" % (mapper, ", ".join(available)),
                  file=sys.stderr)
            return 1
    gl_needed = any(m in ("pt", "raycast", "zsweep", "uvr") for m in mappers)
    if gl_needed and not os.environ.get("DISPLAY"):
        print("uvr-bench: error: VTK's mappers need an X display: run under Testing/with-xvfb.sh",
              file=sys.stderr)
        return 1

    cpu = "unknown CPU"
    if os.path.exists("/proc/cpuinfo"):
        for line in open("/proc/cpuinfo"):
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    print("uvr-bench: %s, %d cores, %s" % (cpu, os.cpu_count(), platform.platform()))
    if gl_needed:
        print("OpenGL: %s" % gl_info())
    print("window %dx%d, %d views, %s opacity, PSNR at %dx%d over the covered pixels"
          % (args.size, args.size, args.views, args.opacity, args.reference_size, args.reference_size))
    header = "%-14s %9s %-14s %9s %9s %10s %10s %9s %9s %9s" % (
        "dataset", "cells", "mapper", "first s", "median s", "16x16 s", "16x16 own", "PSNR ref", "PSNR VTKrc",
        "VTKrc %d" % args.size)
    print(header)
    print("-" * len(header))
    sys.stdout.flush()
    for key in expand(args.datasets, args.data):
        label, grid, name, association = load_dataset(key, args.data)
        cells = grid.GetNumberOfCells()
        prop = scene.standard_property(grid, args.opacity, name=name)
        bounds = grid.GetBounds()
        views = [scene.standard_camera(bounds, 30.0 + k * 360.0 / args.views, 20.0) for k in range(args.views)]
        reference = rc_image = rc_full = full_mask = None
        reference_blend = "composite"
        small = (args.reference_size, args.reference_size)
        if not args.no_psnr:
            reference = scene.reference(grid, prop, views[0], small, array=name)
            if "raycast" in mappers:
                window = make("raycast", grid, prop, args.reference_size, name, association)
                window.render(views[0])
                rc_image = window.image()
                window.close()
                if "cellwalk" in available:
                    window = make("raycast", grid, prop, args.size, name, association)
                    window.render(views[0])
                    rc_full = window.image()
                    window.close()
                    walker = make("cellwalk", grid, prop, args.size, name, association)
                    walker.render(views[0])
                    full_mask = walker.image().GetPointData().GetArray("Alpha")
        runs = [(mapper, "composite") for mapper in mappers if "composite" in args.blends]
        runs += [(mapper, blend) for blend in args.blends if blend != "composite"
                 for mapper in mappers if mapper == "cellwalk" or mapper in scene.UVR_MAPPERS]
        for mapper, blend in runs:
            if mapper == "zsweep" and cells > 50000 and args.mappers is None:
                continue
            column = mapper if blend == "composite" else "%s:%s" % (mapper, blend[:3])
            if blend != reference_blend and not args.no_psnr:
                reference_blend = blend
                reference = scene.reference(grid, prop, views[0], small, array=name, blend=blend)
            renderer = make(mapper, grid, prop, args.size, name, association, blend)
            first = renderer.render(views[0])
            psnr_full = "-"
            if rc_full is not None and mapper != "raycast" and blend == "composite":
                psnr_full = "%.1f" % uvr.vtkVolumeImageComparison.ComputePSNR(rc_full, renderer.image(), full_mask)
            times = [renderer.render(view) for view in views]
            renderer.close()
            tiny = own = "-"
            if mapper != "cellwalk":
                renderer = make(mapper, grid, prop, 16, name, association, blend)
                renderer.render(views[0])
                walls, owns = [], []
                for view in views:
                    walls.append(renderer.render(view))
                    m = renderer.mapper
                    if hasattr(m, "GetSubmitTime"):
                        owns.append(m.GetSortTime() + m.GetDrawTime() - m.GetSubmitTime())
                tiny = "%.4f" % statistics.median(walls)
                if owns:
                    own = "%.4f" % statistics.median(owns)
                renderer.close()
            psnr_ref = psnr_rc = "-"
            if reference is not None:
                renderer = make(mapper, grid, prop, args.reference_size, name, association, blend)
                renderer.render(views[0])
                image = renderer.image()
                renderer.close()
                psnr_ref = "%.1f" % scene.psnr(reference, image)
                if rc_image is not None and mapper != "raycast" and blend == "composite":
                    psnr_rc = "%.1f" % uvr.vtkVolumeImageComparison.ComputePSNR(
                        rc_image, image, scene.coverage(reference))
            print("%-14s %9d %-14s %9.3f %9.3f %10s %10s %9s %9s %9s" % (
                label, cells, column, first, statistics.median(times), tiny, own, psnr_ref, psnr_rc, psnr_full))
            sys.stdout.flush()
    return 0


if __name__ == "__main__":
    sys.exit(main())
