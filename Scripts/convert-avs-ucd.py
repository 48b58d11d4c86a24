#!/usr/bin/env python3
"""Convert an AVS UCD text file (.inp) to VTK XML (.vtu) with UVR's own reader.

Usage: convert-avs-ucd.py INPUT.inp OUTPUT.vtu  (run with the uvr package on PYTHONPATH)
"""
import sys

from vtkmodules.vtkIOXML import vtkXMLUnstructuredGridWriter

from uvr import data


def main(argv):
    if len(argv) != 3:
        print(__doc__.strip(), file=sys.stderr)
        return 2
    grid = data.read_avs_ucd(argv[1])
    writer = vtkXMLUnstructuredGridWriter()
    writer.SetFileName(argv[2])
    writer.SetInputData(grid)
    writer.SetDataModeToAppended()
    writer.SetCompressorTypeToZLib()
    if writer.Write() != 1:
        print("convert-avs-ucd: could not write %s" % argv[2], file=sys.stderr)
        return 1
    print("%s: %d points, %d cells" % (argv[2], grid.GetNumberOfPoints(), grid.GetNumberOfCells()))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
