"""UVR's command-line programs, one module each; `python3 -m uvr <tool>` runs one, and so does the
launcher `uvr-<tool>` in the build's (or the installation's) bin/.

Every tool has main(argv) returning the exit status, and prints errors as one line
("uvr-<tool>: error: ...") rather than a traceback where it can.
"""
import os

# tool name -> (module, one line of what it does)
TOOLS = {
    "render": ("uvr.tools.render", "render an unstructured volume file to a PNG"),
    "bench": ("uvr.tools.bench", "UVR's mappers beside VTK's: time and fidelity, one table"),
    "sort-bench": ("uvr.tools.sort_bench", "the MPVO sort's modes beside vtkCellCenterDepthSort"),
    "split-bench": ("uvr.tools.split_bench", "vtkCrackFreeTetrahedralize beside vtkDataSetTriangleFilter"),
    "cellwalk-scaling": ("uvr.tools.cellwalk_scaling", "the cell walk's frame time over mesh and window sizes"),
    "interaction-bench": ("uvr.tools.interaction_bench", "a moving camera, then still frames: UVR's mapper and VTK's"),
    "native-bench": ("uvr.tools.native_bench", "the walk through hexahedra, wedges and pyramids beside their split and VTK's"),
}


def default_data_dir():
    """UVR's datasets: $UVR_DATA (the launchers set it to the source tree's Testing/Data), else
    $UVR_TEST_DATA (ctest's), else the current folder."""
    return os.environ.get("UVR_DATA") or os.environ.get("UVR_TEST_DATA") or os.getcwd()
