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


def check_converged(label, grid, name, opacity):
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


class TestReferenceConvergence(T.TestCase):
    def test_tornado(self):
        check_converged("tornado", *tornado(), "two-point")

    def test_spx(self):
        check_converged("SPX", *data.load(T.data("SPX.vtu"))[:2], "two-point")

    def test_blunt_fin(self):
        check_converged("Blunt Fin", *data.load(T.data("bluntfinxyz.bin"))[:2], "two-point")

    def test_combustor(self):
        check_converged("Combustor", *data.load(T.data("combxyz.bin"))[:2], "five-point")

    def test_wavelet(self):
        check_converged("wavelet 10^3", scene.wavelet(10), "RTData", "five-point")


if __name__ == "__main__":
    T.main()
