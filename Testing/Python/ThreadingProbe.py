"""Run by TestThreading in each host (/usr/bin/python3, pvpython, pvbatch): prints one line
"PROBE key=value ..." with the SMP backend before and after UVR's entry points and the threads each
of them had."""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import uvrparaview  # noqa: E402,F401  (puts this build's uvr on the path, for pvpython and pvbatch)
import uvr  # noqa: E402
from uvr import scene  # noqa: E402
from vtkmodules.vtkCommonCore import vtkSMPTools  # noqa: E402

before = vtkSMPTools.GetBackend()
voxels = scene.wavelet(12, tetrahedralize=False)
split = uvr.vtkCrackFreeTetrahedralize()
split.SetInputData(voxels)
split.Update()
tets = split.GetOutput()
prop = scene.standard_property(tets)
camera = scene.standard_camera(tets.GetBounds())
_, _, caster = scene.cellwalk(tets, prop, camera, size=(64, 64))
sort = uvr.vtkMPVOVisibilitySort()
sort.SetInput(tets)
sort.SetCamera(camera)
sort.InitTraversal()
mapper = uvr.vtkMPVOProjectedTetrahedraMapper()
mapper.SetBackendToCPU()
scene.render_image(tets, mapper, prop, camera, size=(64, 64))
print("PROBE before=%s after=%s after_threads=%d caster=%d sort=%d mapper=%d" % (
    before, vtkSMPTools.GetBackend(), vtkSMPTools.GetEstimatedNumberOfThreads(),
    caster.GetLastNumberOfThreads(), sort.GetLastNumberOfThreads(), mapper.GetLastNumberOfThreads()))
