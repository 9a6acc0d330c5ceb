<ServerManagerConfiguration>
  <ProxyGroup name="filters">
    <SourceProxy name="TetSpanStructuredToTetrahedra"
                 class="vtkTetSpanStructuredToTetrahedra"
                 label="Structured To Tetrahedra">
      <Documentation
        short_help="Split structured hexahedra into conforming, positively oriented tetrahedra."
        long_help="Splits every hexahedron of 3-D structured grids into tetrahedra.">
        Splits every hexahedron of a structured, rectilinear or image grid (or of all the blocks
        of a multiblock dataset, such as the Plot3D reader's output) into 5 or 6 tetrahedra and
        appends them into one unstructured grid. The split is conforming, every tetrahedron is
        positively oriented, points are shared and point data is passed through. Blanked points
        and cells (Plot3D IBlanking) drop the hexahedra they touch.
      </Documentation>
      <InputProperty name="Input" command="SetInputConnection">
        <ProxyGroupDomain name="groups">
          <Group name="sources"/>
          <Group name="filters"/>
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkStructuredGrid"/>
          <DataType value="vtkRectilinearGrid"/>
          <DataType value="vtkImageData"/>
          <DataType value="vtkMultiBlockDataSet"/>
        </DataTypeDomain>
        <Documentation>
          A vtkStructuredGrid, vtkRectilinearGrid or vtkImageData with 3-D dimensions, or a
          multiblock dataset of them.
        </Documentation>
      </InputProperty>
      <IntVectorProperty name="Mode" command="SetMode" number_of_elements="1" default_values="0">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Five Tetrahedra"/>
          <Entry value="1" text="Six Tetrahedra"/>
        </EnumerationDomain>
        <Documentation>
          Five Tetrahedra: 5 tets per hexahedron, the split alternating with the parity of i+j+k
          so that neighbours' face diagonals match. Six Tetrahedra: the Kuhn (Freudenthal) split,
          6 tets around the main diagonal of every hexahedron.
        </Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="KeepBlankedCells" command="SetKeepBlankedCells"
                         number_of_elements="1" default_values="0">
        <BooleanDomain name="bool"/>
        <Documentation>
          When on, blanking is ignored and every hexahedron is split. When off (default),
          hexahedra that are hidden or touch a hidden point are dropped.
        </Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="NumberOfThreads" command="SetNumberOfThreads"
                         number_of_elements="1" default_values="0" panel_visibility="advanced">
        <IntRangeDomain name="range" min="0" max="256"/>
        <Documentation>
          Number of threads used to generate the tetrahedra; 0 uses all hardware threads.
        </Documentation>
      </IntVectorProperty>
      <Hints>
        <ShowInMenu category="TetSpan"/>
      </Hints>
    </SourceProxy>

    <SourceProxy name="TetSpanTetrahedralConnectivity"
                 class="vtkTetSpanTetrahedralConnectivity"
                 label="Tetrahedral Connectivity">
      <Documentation
        short_help="Tetrahedralize, orient and compute face adjacency of a mesh."
        long_help="Makes a positively oriented tetrahedral mesh with face-neighbour arrays.">
        Splits non-tetrahedral cells (with VTK's Tetrahedralize filter), orients every
        tetrahedron positively and adds the cell arrays TetSpanNeighbors (tet across face i,
        -1 on the boundary) and TetSpanNeighborFaces (local face index in the neighbour, 255 on
        the boundary), with face i opposite vertex i. Field arrays report boundary and
        non-manifold faces, degenerate, flipped and non-finite tets and duplicate points.
      </Documentation>
      <InputProperty name="Input" command="SetInputConnection">
        <ProxyGroupDomain name="groups">
          <Group name="sources"/>
          <Group name="filters"/>
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkUnstructuredGrid"/>
          <DataType value="vtkDataSet"/>
        </DataTypeDomain>
        <Documentation>
          Any dataset; an unstructured grid of tetrahedra is used as it is.
        </Documentation>
      </InputProperty>
      <IntVectorProperty name="SplitNonTetrahedra" command="SetSplitNonTetrahedra"
                         number_of_elements="1" default_values="1">
        <BooleanDomain name="bool"/>
        <Documentation>
          Split non-tetrahedral cells into tetrahedra (quadratic tetrahedra are reduced to their
          corner tetrahedron). When off, such cells are an error and the output is empty.
        </Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="CellDataToPointData" command="SetCellDataToPointData"
                         number_of_elements="1" default_values="1">
        <BooleanDomain name="bool"/>
        <Documentation>
          When the input has cell arrays but no point arrays, average the cell arrays to the
          points first (the renderers interpolate point scalars). The cell arrays are kept.
        </Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="NumberOfThreads" command="SetNumberOfThreads"
                         number_of_elements="1" default_values="0" panel_visibility="advanced">
        <IntRangeDomain name="range" min="0" max="256"/>
        <Documentation>
          Number of threads used to build the adjacency; 0 uses all hardware threads.
        </Documentation>
      </IntVectorProperty>
      <Hints>
        <ShowInMenu category="TetSpan"/>
      </Hints>
    </SourceProxy>
  </ProxyGroup>
</ServerManagerConfiguration>
