<ServerManagerConfiguration>
  <ProxyGroup name="filters">
    <SourceProxy name="CrackFreeTetrahedralize"
                 class="vtkCrackFreeTetrahedralize"
                 label="Crack-Free Tetrahedralize">
      <Documentation
          long_help="Splits every 3D cell of any dataset into tetrahedra so that neighbours split their shared faces identically."
          short_help="Conforming tetrahedralization of mixed-cell meshes.">
        Splits every 3D cell (voxels, hexahedra, wedges, pyramids, prisms, polyhedra,
        quadratic tets) into positively oriented tetrahedra. Every polygon face is
        triangulated from its smallest global point id, so two neighbours always split
        their shared face the same way: the result has no cracks and no T-junctions,
        unlike a per-cell split. Cells whose table split would overlap are retried with
        TetGen. Point data are passed (interpolated at the few Steiner points); cell data
        are copied to every tet of a cell; "vtkOriginalCellIds" gives each tet's input cell.
        0D, 1D and 2D cells are dropped.
      </Documentation>
      <InputProperty name="Input" command="SetInputConnection">
        <ProxyGroupDomain name="groups">
          <Group name="sources" />
          <Group name="filters" />
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkDataSet" />
        </DataTypeDomain>
        <Documentation>Any dataset with 3D cells.</Documentation>
      </InputProperty>
      <IntVectorProperty name="MergePoints"
                         command="SetMergePoints"
                         number_of_elements="1"
                         default_values="0">
        <BooleanDomain name="bool" />
        <Documentation>
          Merge coincident points (within MergeTolerance) before splitting, so that a
          duplicated seam (O-grids, blocks glued without merging) becomes interior. The
          duplicates stay in the output as unused points: point ids and point data do not change.
        </Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="MergeTolerance"
                            command="SetMergeTolerance"
                            number_of_elements="1"
                            default_values="0">
        <DoubleRangeDomain name="range" min="0" />
        <Documentation>
          Absolute distance under which MergePoints merges points; 0 merges exactly equal
          points only.
        </Documentation>
        <Hints>
          <PropertyWidgetDecorator type="GenericDecorator" mode="visibility"
                                   property="MergePoints" value="1" />
        </Hints>
      </DoubleVectorProperty>
      <IntVectorProperty name="ReportCoincidentFaces"
                         command="SetReportCoincidentFaces"
                         number_of_elements="1"
                         default_values="1"
                         panel_visibility="advanced">
        <BooleanDomain name="bool" />
        <Documentation>
          When not merging, count the boundary faces that lie exactly on another boundary
          face (a crack at a duplicated seam) and report them in a warning. Costs one pass
          over the faces, only when duplicated points exist.
        </Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="UseTetGenFallback"
                         command="SetUseTetGenFallback"
                         number_of_elements="1"
                         default_values="1"
                         panel_visibility="advanced">
        <BooleanDomain name="bool" />
        <Documentation>
          Let TetGen retry the cells (non-convex, self-intersecting, large polyhedra) whose
          table split would give overlapping tets. Off keeps the least bad table split.
        </Documentation>
      </IntVectorProperty>
      <Hints>
        <ShowInMenu category="UVR" />
      </Hints>
    </SourceProxy>
  </ProxyGroup>
</ServerManagerConfiguration>
