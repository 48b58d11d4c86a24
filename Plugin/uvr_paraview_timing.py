"""Times "MPVO Volume" against ParaView's "Volume" with "Projected tetra" and "Bunyk ray cast".

    PV_PLUGIN_PATH=<build>/lib/paraview-5.11/plugins/UVR UVR_BINARY_DIR=<build> \\
    PYTHONPATH=<source>/Testing/Python Testing/with-xvfb.sh \\
        pvbatch --force-offscreen-rendering Plugin/uvr_paraview_timing.py [--size 512] [--frames 5]

Same data, view and transfer functions for the three (the standard scene of uvr.scene: two-point
opacity): SPX.vtu (12,936 tets), ParaView's Wavelet source on 30^3 voxels through
Tetrahedralize (135,000 tets), and the Wavelet on 60^3 voxels given as they are, an unstructured grid
of 216,000 hexahedra (MergeBlocks): "Volume" splits them with vtkDataSetTriangleFilter in its data
path, "MPVO Volume" hands them to UVR's mapper, which splits them with vtkCrackFreeTetrahedralize. For each, the first frame (it includes ParaView's data delivery
and the mapper's set-up, e.g. MPVO's face adjacency) and the median of --frames frames, each
turned by 5 degrees of azimuth so that every frame sorts again. Wall-clock seconds of
Render(view), which waits for the frame (offscreen, llvmpipe under Xvfb on this machine).
"""
import argparse
import os
import statistics
import sys
import time

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "Testing", "Python"))
import uvrparaview as P  # noqa: E402
import uvrtesting as T  # noqa: E402
from paraview import simple as pv  # noqa: E402

parser = argparse.ArgumentParser()
parser.add_argument("--size", type=int, default=512)
parser.add_argument("--frames", type=int, default=5)
parser.add_argument("--datasets", nargs="+", default=["spx", "wavelet30", "hexahedra60"],
                    help="spx, wavelet30 (tets), hexahedra60 (the 60^3 wavelet's voxels, unsplit)")
args = parser.parse_args()
P.load_plugin()

spx = pv.XMLUnstructuredGridReader(FileName=[T.data("SPX.vtu")])
spx.PointArrayStatus = ["density"]
wavelet = pv.Wavelet(WholeExtent=[-15, 15, -15, 15, -15, 15])
datasets = {"spx": ("SPX", spx, "density", None),
            "wavelet30": ("wavelet 30^3", pv.Tetrahedralize(Input=wavelet), "RTData", 1.0),
            "hexahedra60": ("hexahedra 60^3",
                            pv.MergeBlocks(Input=pv.Wavelet(WholeExtent=[-30, 30, -30, 30, -30, 30])), "RTData", 1.0)}
datasets = [datasets[key] for key in args.datasets]
modes = [("MPVO Volume", "MPVO Volume", None),
         ("Projected tetra", "Volume", "Projected tetra"),
         ("Bunyk ray cast", "Volume", "Bunyk ray cast")]

print("%-14s %-16s %8s %12s %14s" % ("dataset", "mapper", "cells", "first (s)", "median (s)"))
for label, source, array, unit in datasets:
    source.UpdatePipeline()
    cells = source.GetDataInformation().GetNumberOfCells()
    bounds = P.bounds(source)
    for name, representation, mapper in modes:
        view = P.make_view((args.size, args.size))
        P.set_standard_camera(view, bounds)
        display = P.show(source, view, array, representation, mapper=mapper, unit_distance=unit)
        start = time.perf_counter()
        pv.Render(view)
        first = time.perf_counter() - start
        times = []
        for _ in range(args.frames):
            view.GetActiveCamera().Azimuth(5.0)
            start = time.perf_counter()
            pv.Render(view)
            times.append(time.perf_counter() - start)
        through = representation == "MPVO Volume" and P.mapper_gets_cells_unsplit(display)
        print("%-14s %-16s %8d %12.3f %14.3f%s" % (label, name, cells, first, statistics.median(times),
                                                 "  (cells handed to the mapper unsplit)" if through else ""))
        sys.stdout.flush()
        pv.Hide(source, view)
        pv.Delete(view)
