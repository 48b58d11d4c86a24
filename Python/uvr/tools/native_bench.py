"""uvr-native-bench: the walk through the mesh's own cells beside the walk through its split, and VTK's.

Per dataset (hexahedral and mixed meshes as users have them), in one process: vtkCellWalkRayCaster
walking the cells as they are (native) and after the crack-free split (SplitCells), and VTK's ray
caster and projected tetrahedra after vtkDataSetTriangleFilter (which VTK's mappers need). Prints,
per renderer: the walk state's memory (WalkMemorySize; VTK's: the tetrahedral grid's
GetActualMemorySize, a lower bound of what its mappers hold), the first frame including all set-up
(the split and vtkDataSetTriangleFilter included), the median of --frames further frames from
cameras 10 degrees apart, all at --size x --size, and the covered-pixel PSNR of a --psnr-size image
against the marched reference sampling the native cells (VTK's images: 8-bit). The two walks'
frames are rendered in turn, camera by camera, and the native / split ratio of each pair is
summarised under the table: on a noisy machine that ratio is steadier than either median.
"""
import argparse
import statistics
import sys
import time

from uvr.tools import default_data_dir


def parse(argv):
    parser = argparse.ArgumentParser(prog="uvr-native-bench", description=__doc__.split("\n\n")[0])
    parser.add_argument("--datasets", nargs="+",
                        default=["wavelet60", "bluntfin", "combustor", "mixed16", "glued16"],
                        help="waveletN (N^3 hexahedra), bluntfin, combustor (PLOT3D grids as hexahedra), "
                             "mixedN (N^3 cubes of hexahedra, pyramids, wedges and tetrahedra, conforming), "
                             "gluedN (N^3 cubes of the four types in layers glued without matching faces)")
    parser.add_argument("--renderers", nargs="+", default=["native", "split", "raycast", "pt"])
    parser.add_argument("--size", type=int, default=512)
    parser.add_argument("--psnr-size", type=int, default=128)
    parser.add_argument("--frames", type=int, default=5)
    parser.add_argument("--data", default=default_data_dir(),
                        help="folder of UVR's datasets (default: $UVR_DATA, which the launchers set)")
    return parser.parse_args(argv)


def load(label, folder):
    import os
    from uvr import data, scene
    from vtkmodules.vtkFiltersCore import vtkAppendFilter
    if label.startswith("wavelet"):
        return scene.hexahedra(scene.wavelet(int(label[7:]), tetrahedralize=False)), "RTData"
    if label.startswith("mixed"):
        return scene.mixed_cells(int(label[5:]), conforming=True), "field"
    if label.startswith("glued"):
        return scene.mixed_cells(int(label[5:])), "field"
    files = {"bluntfin": "bluntfinxyz.bin", "combustor": "combxyz.bin"}
    structured = data.read(os.path.join(folder, files[label]), keep_structured=True)
    append = vtkAppendFilter()
    append.SetInputData(structured)
    append.Update()
    grid = append.GetOutput()
    return grid, data.pick_array(grid)[0]


def cell_walk(grid, name, prop, camera, size, split):
    from uvr import vtkCellWalkRayCaster
    caster = vtkCellWalkRayCaster()
    caster.SetInputData(grid)
    caster.SetArrayName(name)
    caster.SetVolumeProperty(prop)
    caster.SetCamera(camera)
    caster.SetSize(size, size)
    caster.SetSplitCells(split)
    return caster


def run_walks(grid, name, prop, cameras, args, walks):
    """The walks' first frames (set-up included), then their frames camera by camera in turn, so
    that this machine's noise falls on each walk alike; per walk: memory, first frame, median
    frame, the PSNR-sized image and the frame times."""
    casters = {}
    for renderer in walks:
        caster = cell_walk(grid, name, prop, cameras[0], args.size, renderer == "split")
        start = time.perf_counter()
        ok = caster.Render()
        first = time.perf_counter() - start
        if not ok:
            raise RuntimeError("the cell walk failed")
        used = "native" if caster.GetLastRenderNative() else "split"
        if used != renderer:
            raise RuntimeError("asked for the %s walk, the caster used the %s one" % (renderer, used))
        casters[renderer] = (caster, first, [])
    for camera in cameras[1:]:
        for renderer in walks:
            caster, _, times = casters[renderer]
            caster.SetCamera(camera)
            start = time.perf_counter()
            caster.Render()
            times.append(time.perf_counter() - start)
    results = {}
    for renderer in walks:
        caster, first, times = casters[renderer]
        small = cell_walk(grid, name, prop, cameras[0], args.psnr_size, renderer == "split")
        small.Render()
        results[renderer] = (caster.GetWalkMemorySize(), first, statistics.median(times), small.GetOutput(), times)
    return results


def run_vtk(grid, name, prop, cameras, args, mapper_name):
    from uvr import scene
    from vtkmodules.vtkFiltersGeneral import vtkDataSetTriangleFilter
    start = time.perf_counter()
    split = vtkDataSetTriangleFilter()
    split.SetInputData(grid)
    split.TetrahedraOnlyOn()
    split.Update()
    tets = split.GetOutput()
    window = scene.Window(tets, scene.make_vtk_mapper(mapper_name), prop, size=(args.size, args.size), array=name)
    window.render(cameras[0])
    first = time.perf_counter() - start
    times = [window.render(camera) for camera in cameras[1:]]
    window.close()
    image = scene.render_image(tets, scene.make_vtk_mapper(mapper_name), prop, cameras[0], array=name,
                               size=(args.psnr_size, args.psnr_size))
    return tets.GetActualMemorySize() * 1024, first, statistics.median(times), image


def main(argv=None):
    args = parse(sys.argv[1:] if argv is None else argv)
    from uvr import scene, vtkVolumeImageComparison
    rows = []
    ratios = []
    for label in args.datasets:
        grid, name = load(label, args.data)
        grid.GetPointData().SetActiveScalars(name)
        prop = scene.standard_property(grid, "five-point", name=name)
        bounds = grid.GetBounds()
        cameras = [scene.standard_camera(bounds, azimuth=30.0 + 10.0 * k) for k in range(args.frames + 1)]
        reference = scene.reference(grid, prop, cameras[0], size=(args.psnr_size, args.psnr_size), array=name)
        covered = scene.coverage(reference)
        walks = [r for r in args.renderers if r in ("native", "split")]
        walked = run_walks(grid, name, prop, cameras, args, walks) if walks else {}
        if len(walks) == 2:
            pairs = [a / b for a, b in zip(walked["native"][4], walked["split"][4])]
            ratios.append((label, statistics.median(pairs), min(pairs), max(pairs)))
        for renderer in args.renderers:
            if renderer in walked:
                memory, first, frame, image, _ = walked[renderer]
            else:
                memory, first, frame, image = run_vtk(grid, name, prop, cameras, args, renderer)
            value = vtkVolumeImageComparison.ComputePSNR(reference, image, covered)
            rows.append((label, grid.GetNumberOfCells(), renderer, memory / 2.0 ** 20, first, frame, value))
            print("%-10s %-8s done" % (label, renderer), file=sys.stderr, flush=True)
    print("%-10s %8s %-8s %10s %10s %10s %9s" % ("dataset", "cells", "renderer", "state MiB", "first s",
                                                "frame s", "PSNR dB"))
    for label, cells, renderer, memory, first, frame, value in rows:
        print("%-10s %8d %-8s %10.1f %10.3f %10.3f %9.1f" % (label, cells, renderer, memory, first, frame, value))
    print("(%d x %d frames, median of %d; PSNR at %d x %d against the marched reference of the native cells)"
          % (args.size, args.size, args.frames, args.psnr_size, args.psnr_size))
    if ratios:
        print("native / split frame time, the walks' frames in turn (median of %d pairs, min - max):"
              % args.frames)
        for label, median, least, most in ratios:
            print("%-10s %6.2f (%.2f - %.2f)" % (label, median, least, most))
    return 0


if __name__ == "__main__":
    sys.exit(main())
