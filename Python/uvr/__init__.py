"""UVR: exact unstructured volume rendering for VTK and ParaView.

The VTK classes of the modules uvrFilters, uvrRendering (the CPU renderers)
and uvrRenderingOpenGL2 (the mapper; absent from a build without OpenGL) are
importable from here; uvr.data loads every file format UVR ships test data in, and
uvr.scene sets up the standard transfer functions and camera of the tests.
"""
from .uvrFilters import *  # noqa: F401,F403
from .uvrRendering import *  # noqa: F401,F403
try:
    from .uvrRenderingOpenGL2 import *  # noqa: F401,F403
except ImportError:  # built with UVR_ENABLE_OPENGL=OFF
    pass

__version__ = "0.1.0"
