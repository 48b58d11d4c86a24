"""pvbatch script of TestParaViewMPI: renders the wavelet and blood_vessels with "MPVO Volume".

pvbatch --force-offscreen-rendering ParaViewMPVORender.py OUTPUT_PREFIX
(under mpiexec with any number of ranks). Writes OUTPUT_PREFIX-wavelet.png and
OUTPUT_PREFIX-vessels.png and OUTPUT_PREFIX-hexahedra.png (rank 0), and prints one line per picture with the number of ranks.
The transfer functions use fixed ranges (the same on any number of ranks).
"""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import uvrparaview as P  # noqa: E402
import uvrtesting as T  # noqa: E402
from paraview import simple as pv  # noqa: E402
from paraview import servermanager  # noqa: E402

prefix = sys.argv[1]
ranks = servermanager.vtkProcessModule.GetProcessModule().GetNumberOfLocalPartitions()
CrackFreeTetrahedralize = P.load_plugin()
SIZE = (256, 256)


def render(name, source, array, value_range, unit_distance=None):
    view = P.make_view(SIZE)
    bounds = P.bounds(source)
    P.set_standard_camera(view, bounds)
    display = P.show(source, view, array, "MPVO Volume", value_range=value_range, unit_distance=unit_distance)
    path = "%s-%s.png" % (prefix, name)
    pv.Render(view)
    pv.SaveScreenshot(path, view, ImageResolution=list(SIZE), TransparentBackground=0)
    passed = P.mapper_gets_cells_unsplit(display)
    print("rendered %s on %d rank(s): %d cells%s -> %s" % (
        name, ranks, source.GetDataInformation().GetNumberOfCells(),
        " (handed to the mapper unsplit)" if passed else "", path))
    sys.stdout.flush()
    pv.Delete(view)


wavelet = pv.Wavelet()  # 20^3 voxels; split into pieces by rank
tets = pv.Tetrahedralize(Input=wavelet)
render("wavelet", tets, "RTData", (37.35, 276.83), unit_distance=1.0)

vessels = pv.XMLPartitionedUnstructuredGridReader(FileName=[T.data("blood_vessels/T0000000500.pvtu")])
vessels.PointArrayStatus = ["node_value"]
vessel_tets = CrackFreeTetrahedralize(Input=vessels, MergePoints=1)  # the pieces duplicate their seams
render("vessels", vessel_tets, "node_value", P.point_range(vessel_tets, "node_value"))

voxels = pv.MergeBlocks(Input=wavelet)  # the wavelet's 8,000 voxels as an unstructured grid
render("hexahedra", voxels, "RTData", (37.35, 276.83), unit_distance=1.0)
