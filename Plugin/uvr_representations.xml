<ServerManagerConfiguration>
  <ProxyGroup name="representations">
    <!-- ParaView's unstructured-grid volume representation with UVR's mappers added
         (vtkMPVOVolumeRepresentation); everything else is inherited. -->
    <RepresentationProxy name="MPVOVolumeRepresentation"
                         class="vtkMPVOVolumeRepresentation"
                         processes="client|renderserver|dataserver"
                         si_class="vtkSIUnstructuredGridVolumeRepresentationProxy"
                         base_proxygroup="representations"
                         base_proxyname="UnstructuredGridVolumeRepresentation">
      <Documentation>
        Volume rendering of unstructured grids by UVR: projected tetrahedra drawn in
        Williams' MPVO visibility order, each ray segment integrated exactly.
      </Documentation>
      <!-- Replaces (override) the inherited property: other default, only UVR's mappers offered. -->
      <StringVectorProperty name="SelectMapper"
                            override="1"
                            command="SetActiveVolumeMapper"
                            number_of_elements="1"
                            default_values="MPVO">
        <StringListDomain name="list">
          <String value="MPVO" />
          <String value="MPVO sort + VTK PT" />
        </StringListDomain>
        <Documentation>
          MPVO: UVR's projected-tetrahedra mapper, with exact ray integration through each
          tetrahedron, composited in 32-bit floating point. MPVO sort + VTK PT: VTK's own
          projected-tetrahedra mapper with the MPVO order in place of its cell-centre depth
          sort (exact order, but VTK's per-vertex, approximate integration).
        </Documentation>
      </StringVectorProperty>
      <IntVectorProperty name="SortMode"
                         command="SetSortMode"
                         number_of_elements="1"
                         default_values="1">
        <EnumerationDomain name="enum">
          <Entry value="0" text="MPVO" />
          <Entry value="1" text="MPVONC" />
          <Entry value="2" text="MPVONC, deferred boundary" />
          <Entry value="3" text="Image-space exact" />
        </EnumerationDomain>
        <Documentation>
          Visibility ordering of the tetrahedra. MPVO: relations across interior faces
          only; exact for convex, connected, acyclic meshes (Delaunay meshes from every
          viewpoint). MPVONC (default): boundary cells that no interior face orders are
          released farthest first, which separates disconnected parts. MPVONC, deferred
          boundary: every boundary cell that becomes ready waits for its turn by depth;
          helps connected non-convex meshes (a U seen across its gap) at about twice the
          sort time. None of these three is exact for non-convex meshes. Image-space exact:
          the boundary faces are also ray-tested at the frame's pixel centres, which orders
          cells that see each other across empty space: exact along every pixel's ray for an
          acyclic mesh, convex or not (with "MPVO sort + VTK PT", along a 512 x 512 grid).
        </Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="IntegrationMode"
                         command="SetIntegrationMode"
                         number_of_elements="1"
                         default_values="0">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Exact" />
          <Entry value="1" text="Averaged" />
        </EnumerationDomain>
        <Documentation>
          How the MPVO mapper integrates the ray segment through each tetrahedron. Exact
          (default): the segment is split at the transfer functions' nodes and each piece is
          integrated in closed form (emission-absorption, attenuation = opacity /
          ScalarOpacityUnitDistance). Averaged: the mean colour of the segment's ends and
          alpha = 1 - exp(-mean attenuation x length); cheaper, wrong for thick cells and
          opacity maps with interior nodes. Not used by "MPVO sort + VTK PT".
        </Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="BlendMode"
                         command="SetBlendMode"
                         number_of_elements="1"
                         default_values="0">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Composite" />
          <Entry value="1" text="Maximum intensity" />
          <Entry value="2" text="Minimum intensity" />
          <Entry value="3" text="Average intensity" />
          <Entry value="4" text="Additive" />
          <Entry value="16" text="Absorption" />
        </EnumerationDomain>
        <Documentation>
          How the MPVO mapper turns the segments along each ray into a pixel, exactly on linear
          tetrahedra. Composite (default): emission and absorption. Maximum / Minimum intensity:
          the colour and opacity of the largest / smallest value on the ray (MIP, MinIP).
          Average intensity: grey, the opacity-weighted mean of the value (normalised by the
          data range) over the ray's length in the Average range. Additive: grey, the integral
          of opacity times the normalised value. Absorption: attenuation without emission (an
          X-ray-like image). Both backends draw every mode. Not used by "MPVO sort + VTK PT".
        </Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="AverageIPScalarRange"
                            command="SetAverageIPScalarRange"
                            number_of_elements="2"
                            default_values="-1e+299 1e+299">
        <Documentation>
          Average intensity counts only the values in this range (inclusive). Default: all.
        </Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="Backend"
                         command="SetBackend"
                         number_of_elements="1"
                         default_values="0">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Auto" />
          <Entry value="1" text="OpenGL" />
          <Entry value="2" text="CPU" />
        </EnumerationDomain>
        <Documentation>
          Which renderer the MPVO mapper uses. Auto (default): the CPU ray caster (UVR's exact
          cell walk, on every core) under a software OpenGL such as Mesa's llvmpipe, where it
          is faster, the OpenGL projected tetrahedra otherwise. OpenGL, CPU: that one always.
          Both give the same exact picture. Not used by "MPVO sort + VTK PT".
        </Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="ProjectionMethod"
                         command="SetProjectionMethod"
                         number_of_elements="1"
                         default_values="0">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Back faces" />
          <Entry value="1" text="Shirley-Tuchman" />
        </EnumerationDomain>
        <Documentation>
          How the OpenGL backend turns each tetrahedron into fragments. Back faces (default):
          its faces turned away from the eye, each fragment clips its ray against the four
          planes. Shirley-Tuchman: the projection classified into 3 or 4 triangles about a
          thick vertex whose ends are interpolated (needs OpenGL 4.0). The same picture; their
          speed differs by GPU (under llvmpipe, Back faces is faster).
        </Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="SplitCells"
                         command="SetSplitCells"
                         number_of_elements="1"
                         default_values="0">
        <BooleanDomain name="bool" />
        <Documentation>
          Off (default): the CPU backend walks hexahedra, voxels, wedges and pyramids as they
          are, with their own interpolation (trilinear in a hexahedron), and needs no split
          into tetrahedra (a fraction of the memory). On: they are split into tetrahedra first
          (a piecewise-linear field), as the OpenGL backend always does: for comparison.
        </Documentation>
      </IntVectorProperty>
      <!-- end of MPVOVolumeRepresentation -->
    </RepresentationProxy>

    <!-- "MPVO Volume" among the representation types of unstructured grids, next to
         "Volume", sharing its colour map, opacity map and unit distance. -->
    <Extension name="UnstructuredGridRepresentation">
      <RepresentationType subproxy="MPVOVolumeRepresentation" text="MPVO Volume" />
      <SubProxy>
        <Proxy name="MPVOVolumeRepresentation"
               proxygroup="representations"
               proxyname="MPVOVolumeRepresentation" />
        <!-- colour array, lookup table, transform, ... as the surface (and "Volume") -->
        <ShareProperties subproxy="SurfaceRepresentation">
          <Exception name="Input" />
          <Exception name="Visibility" />
        </ShareProperties>
        <!-- opacity map, unit distance, separate opacity array, ... as "Volume" -->
        <ShareProperties subproxy="VolumeRepresentation">
          <Exception name="Input" />
          <Exception name="Visibility" />
          <Exception name="SelectMapper" />
        </ShareProperties>
        <ExposedProperties>
          <PropertyGroup label="MPVO Volume">
            <Property name="SelectMapper" exposed_name="MPVOMapper" />
            <Property name="SortMode" exposed_name="MPVOSortMode" />
            <Property name="IntegrationMode" exposed_name="MPVOIntegrationMode" />
            <Property name="BlendMode" exposed_name="MPVOBlendMode" />
            <Property name="AverageIPScalarRange" exposed_name="MPVOAverageRange" />
            <Property name="Backend" exposed_name="MPVOBackend" />
            <Property name="ProjectionMethod" exposed_name="MPVOProjectionMethod" />
            <Property name="SplitCells" exposed_name="MPVOSplitCells" />
            <Hints>
              <PropertyWidgetDecorator type="GenericDecorator"
                                       mode="visibility"
                                       property="Representation"
                                       value="MPVO Volume" />
            </Hints>
          </PropertyGroup>
          <!-- ParaView shows its own "Volume Rendering" group for "Volume" only: the opacity map and
               unit distance again here, for "MPVO Volume" (shared with Volume's, so the Color Map
               Editor and these edit the same). -->
          <PropertyGroup label="Volume Rendering">
            <Property name="ScalarOpacityFunction" exposed_name="MPVOScalarOpacityFunction" />
            <Property name="ScalarOpacityUnitDistance" exposed_name="MPVOScalarOpacityUnitDistance" />
            <Hints>
              <PropertyWidgetDecorator type="GenericDecorator"
                                       mode="visibility"
                                       property="Representation"
                                       value="MPVO Volume" />
            </Hints>
          </PropertyGroup>
        </ExposedProperties>
      </SubProxy>
    </Extension>
  </ProxyGroup>
</ServerManagerConfiguration>
