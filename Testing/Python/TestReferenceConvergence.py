"""The marched reference is converged: halving its step changes the image by less than 0.25/255.

Measured as the RMSE of RGB over the covered pixels between StepsPerDiagonal
1000 (the default) and 2000, at 128 x 128 in the standard view, on the
tornado, SPX, Blunt Fin, Combustor and a 10^3 wavelet with the five-point
opacity function. The largest single-pixel change is stated too.
"""
import uvrtesting as T
import uvr
from uvr import data, scene
from vtkmodules.vtkCommonCore import vtkObject

vtkObject.GlobalWarningDisplayOff()
compare = uvr.vtkVolumeImageComparison


def tornado():
    source = uvr.vtkTornadoSource()
    source.Update()
    return source.GetOutput(), "VelocityMagnitude"


cases = [("tornado", tornado, "two-point"),
         ("SPX", lambda: data.load(T.data("SPX.vtu"))[:2], "two-point"),
         ("Blunt Fin", lambda: data.load(T.data("bluntfinxyz.bin"))[:2], "two-point"),
         ("Combustor", lambda: data.load(T.data("combxyz.bin"))[:2], "five-point"),
         ("wavelet 10^3", lambda: (scene.wavelet(10), "RTData"), "five-point")]
for label, make, opacity in cases:
    grid, name = make()
    prop = scene.standard_property(grid, opacity, name=name)
    camera = scene.standard_camera(grid.GetBounds())
    coarse = scene.reference(grid, prop, camera, (128, 128), 1000, array=name)
    fine = scene.reference(grid, prop, camera, (128, 128), 2000, array=name)
    mask = scene.coverage(coarse)
    rmse = compare.ComputeRMSE(coarse, fine, mask) * 255
    worst = compare.ComputeMaxDifference(coarse, fine, mask) * 255
    T.figure("%s %s: RMSE 1000 vs 2000 steps (/255)" % (label, opacity), rmse)
    T.figure("%s %s: max pixel change (/255)" % (label, opacity), worst)
    T.check(compare.CountMaskedPixels(coarse, mask) > 1000, "%s covers more than 1000 pixels" % label)
    T.check(rmse < 0.25, "%s: halving the step changes the image by %.3f/255 < 0.25/255" % (label, rmse))
T.finish()
