"""Writes the stress corpus, Testing/Data/Stress/*.vtu, from the generators in Testing/Python/uvrstress.py.

    /usr/bin/python3 Scripts/generate-stress-meshes.py [OUTPUT_FOLDER]

Unstructured hexahedra with a point array "s" (a smooth function of the coordinates), each with one
of the awkward features of real CFD and FEM meshes; python.TestStressMeshes renders every file with
every backend against the marched reference. The output is deterministic: running this again
rewrites the same files.
"""
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "Testing", "Python"))
import uvrstress as S  # noqa: E402
from vtkmodules.vtkIOXML import vtkXMLUnstructuredGridWriter  # noqa: E402

out = sys.argv[1] if len(sys.argv) > 1 else os.path.join(HERE, "..", "Testing", "Data", "Stress")
os.makedirs(out, exist_ok=True)
for name, grid in S.corpus():
    writer = vtkXMLUnstructuredGridWriter()
    writer.SetFileName(os.path.join(out, name + ".vtu"))
    writer.SetInputData(grid)
    writer.SetDataModeToBinary()
    writer.SetCompressorTypeToZLib()
    if not writer.Write():
        sys.exit("could not write %s" % writer.GetFileName())
    print("%-28s %6d cells %6d points" % (name, grid.GetNumberOfCells(), grid.GetNumberOfPoints()))
