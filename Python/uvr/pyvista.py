"""UVR in pyvista: add_volume(plotter, mesh, ...) draws an unstructured volume with UVR's mapper
(vtkMPVOProjectedTetrahedraMapper: exact integration, every cell type, CPU or OpenGL backend) in a
pyvista Plotter, with pyvista's own argument conventions (scalars by name or array, a matplotlib
colour map name, opacity as a transfer-function name or a list, clim).

    import pyvista as pv, uvr.pyvista
    plotter = pv.Plotter()
    uvr.pyvista.add_volume(plotter, pv.read("SPX.vtu"), scalars="density", cmap="coolwarm", opacity="linear")
    plotter.show()

pyvista's own Plotter.add_volume on an unstructured grid uses VTK's ray caster (no exact
integration, hexahedra split by vtkDataSetTriangleFilter).
"""
import numpy as np


def add_volume(plotter, mesh, scalars=None, clim=None, cmap=None, opacity="linear", n_colors=256,
               opacity_unit_distance=None, blend_mode="composite", shade=False, backend="auto",
               name=None, reset_camera=None):
    """Adds the volume to the plotter; returns the vtkVolume.

    mesh: any pyvista (or VTK) dataset with 3D cells; not an unstructured grid: cast to one.
    scalars: a point or cell array's name, or an array of one value per point (or cell), added to
    the mesh. clim: (lo, hi); default the finite range. cmap: a matplotlib colour map name (default
    pyvista's theme's). opacity: a pyvista opacity transfer function name ('linear', 'sigmoid',
    'geom', ...) or a list of values spread over clim. opacity_unit_distance: default the mesh's
    bounding-box diagonal / 50. blend_mode: composite, maximum, minimum, average, additive,
    absorption. shade: lighting by the plotter's lights. backend: auto, opengl, cpu.
    """
    import pyvista
    from uvr import vtkMPVOProjectedTetrahedraMapper as Mapper
    from uvr import scene
    from vtkmodules.vtkCommonDataModel import vtkPiecewiseFunction
    from vtkmodules.vtkRenderingCore import vtkColorTransferFunction, vtkVolume, vtkVolumeProperty

    grid = mesh if isinstance(mesh, pyvista.UnstructuredGrid) else pyvista.wrap(mesh).cast_to_unstructured_grid()
    if scalars is None:
        scalars = grid.active_scalars_name
        if scalars is None:
            raise ValueError("add_volume: the mesh has no active scalars; name an array with scalars=")
    if not isinstance(scalars, str):
        values = np.asarray(scalars)
        if values.shape[0] == grid.n_points:
            grid.point_data["uvr scalars"] = values
        elif values.shape[0] == grid.n_cells:
            grid.cell_data["uvr scalars"] = values
        else:
            raise ValueError("add_volume: %d scalars for %d points and %d cells" %
                             (values.shape[0], grid.n_points, grid.n_cells))
        scalars = "uvr scalars"
    association = grid.get_array_association(scalars)
    data = grid.point_data if association == pyvista.FieldAssociation.POINT else grid.cell_data
    values = np.asarray(data[scalars], dtype=float)
    if values.ndim > 1:
        values = np.linalg.norm(values, axis=1)
    finite = values[np.isfinite(values)]
    if finite.size == 0:
        raise ValueError("add_volume: array '%s' has no finite values" % scalars)
    lo, hi = clim if clim is not None else (float(finite.min()), float(finite.max()))
    if not hi > lo:
        hi = lo + 1.0

    lookup = pyvista.LookupTable(cmap=cmap or pyvista.global_theme.cmap, n_values=n_colors)
    color = vtkColorTransferFunction()
    for k in range(n_colors):
        r, g, b, _ = lookup.GetTableValue(k)
        color.AddRGBPoint(lo + (hi - lo) * k / (n_colors - 1), r, g, b)
    if isinstance(opacity, str):
        ramp = pyvista.opacity_transfer_function(opacity, n_colors)
        ramp = np.asarray(ramp, dtype=float)
        if ramp.max() > 1.0:  # some of pyvista's come as 0-255
            ramp = ramp / 255.0
    else:
        ramp = np.asarray(opacity, dtype=float)
    scalar_opacity = vtkPiecewiseFunction()
    for k, value in enumerate(ramp):
        scalar_opacity.AddPoint(lo + (hi - lo) * k / max(len(ramp) - 1, 1), float(value))
    prop = vtkVolumeProperty()
    prop.SetColor(color)
    prop.SetScalarOpacity(scalar_opacity)
    prop.SetScalarOpacityUnitDistance(opacity_unit_distance or scene.diagonal(grid.bounds) / 50.0)
    prop.SetInterpolationTypeToLinear()
    if shade:
        prop.ShadeOn()

    mapper = Mapper()
    mapper.SetInputData(grid)
    mapper.SelectScalarArray(scalars)
    if association == pyvista.FieldAssociation.POINT:
        mapper.SetScalarModeToUsePointFieldData()
    else:
        mapper.SetScalarModeToUseCellFieldData()
    mapper.SetBlendMode(scene.BLEND_MODES[blend_mode])
    mapper.SetBackend({"auto": Mapper.AUTO, "opengl": Mapper.OPENGL, "cpu": Mapper.CPU}[backend])
    volume = vtkVolume()
    volume.SetMapper(mapper)
    volume.SetProperty(prop)
    plotter.add_actor(volume, reset_camera=reset_camera, name=name)
    return volume
