# The ParaView plugin "UVR": UVR's three VTK modules (built at the top level, shared with the
# Python package) and the representation module (Representation/, which needs
# ParaView::RemotingViews: built by paraview_add_plugin from its vtk.module, into the plugin's
# folder), client-server wrapped, plus the server-manager XML. The plugin lands at
#   <build>/lib/paraview-<major>.<minor>/plugins/UVR/UVR.so
# Load it with PV_PLUGIN_PATH=<that folder> (paraview, pvpython, pvbatch) or LoadPlugin(path).
paraview_add_plugin(UVR
  VERSION "${PROJECT_VERSION}"
  # The in-GUI help pages need Qt's xmlpatterns, which Debian's ParaView does not bring.
  XML_DOCUMENTATION OFF
  MODULES UVR::Filters UVR::Rendering UVR::RenderingOpenGL2 UVR::ParaViewRepresentation
  MODULE_FILES "${CMAKE_CURRENT_SOURCE_DIR}/Representation/vtk.module"
  MODULE_ARGS PACKAGE UVRParaView INSTALL_HEADERS OFF TEST_DIRECTORY_NAME NONE
  SERVER_MANAGER_XML
    uvr_filters.xml
    uvr_representations.xml)
