# The ParaView plugin "UVR": UVR's three VTK modules and the representation module
# (Representation/, built at the top level because it needs ParaView::RemotingViews),
# client-server wrapped, plus the server-manager XML. paraview_plugin_build() in the
# top-level CMakeLists.txt puts the plugin at
#   <build>/lib/paraview-<major>.<minor>/plugins/UVR/UVR.so
# Load it with PV_PLUGIN_PATH=<that folder> (paraview, pvpython, pvbatch) or LoadPlugin(path).
paraview_add_plugin(UVR
  VERSION "${PROJECT_VERSION}"
  # The in-GUI help pages need Qt's xmlpatterns, which Debian's ParaView does not bring.
  XML_DOCUMENTATION OFF
  MODULES UVR::Filters UVR::Rendering UVR::RenderingOpenGL2 UVR::ParaViewRepresentation
  SERVER_MANAGER_XML
    uvr_filters.xml
    uvr_representations.xml)
