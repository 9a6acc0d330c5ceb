<ServerManagerConfiguration>
  <ProxyGroup name="representations">
    <!-- The TetSpan volume representation. It derives from ParaView's unstructured-grid volume
         representation to inherit its properties (colour and opacity transfer functions,
         scalar array, unit distance, block selection...). Attributes are not inherited with
         base_proxyname, so the proxy is a plain vtkSIProxy: the built-in mappers of
         vtkSIUnstructuredGridVolumeRepresentationProxy are not registered and the inherited
         SelectMapper is ignored; vtkTetSpanVolumeRepresentation registers its own mapper. -->
    <RepresentationProxy name="TetSpanVolumeRepresentation"
                         class="vtkTetSpanVolumeRepresentation"
                         processes="client|renderserver|dataserver"
                         base_proxygroup="representations"
                         base_proxyname="UnstructuredGridVolumeRepresentation">
      <Documentation
        short_help="Exact CPU direct volume rendering of tetrahedral grids (TetSpan)."
        long_help="Volume rendering of unstructured grids with vtkTetSpanVolumeMapper.">
        Renders the tetrahedra of an unstructured grid with the TetSpan CPU ray caster
        (vtkTetSpanVolumeMapper), using the colour map and the opacity transfer function of
        the coloring array exactly like ParaView's built-in Volume representation. Non
        tetrahedral cells are split by ParaView's volume preprocessing.
      </Documentation>
      <IntVectorProperty name="TetSpanAlgorithm" command="SetAlgorithm"
                         number_of_elements="1" default_values="0">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Koyamada"/>
          <Entry value="1" text="SBRC"/>
          <Entry value="2" text="H-SBRC EA"/>
          <Entry value="3" text="H-SBRC BBA"/>
          <Entry value="4" text="Melting Cells"/>
          <Entry value="5" text="Auto"/>
        </EnumerationDomain>
        <Documentation>
          Ray traversal algorithm. Koyamada: walk from cell to cell through face adjacency,
          entering at the boundary faces. SBRC: scanline-based ray casting. H-SBRC EA / BBA:
          hierarchical SBRC with exact-area or bounding-box-area cost estimates. Melting
          Cells: front-to-back cell sweep. Auto: the first frames of a scene (mesh, image
          size, sampling) try Koyamada, H-SBRC BBA and Melting Cells, later frames use the
          fastest. All give
          the same exact image; only the speed and memory differ. Algorithms that are not
          available yet fall back to Koyamada with a warning.
        </Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="TetSpanSamplingMode" command="SetSamplingMode"
                         number_of_elements="1" default_values="2">
        <EnumerationDomain name="enum">
          <Entry value="0" text="MidPoint"/>
          <Entry value="1" text="Equidistant"/>
          <Entry value="2" text="Exact"/>
        </EnumerationDomain>
        <Documentation>
          How the optical integral is evaluated inside each tetrahedron. MidPoint: one sample
          at the middle of the ray segment. Equidistant: a sample every Sample Distance world
          units. Exact: analytic integration of the linear scalar through the piecewise
          linear transfer functions (default).
        </Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="TetSpanSampleDistance" command="SetSampleDistance"
                            number_of_elements="1" default_values="0">
        <DoubleRangeDomain name="range" min="0"/>
        <Documentation>
          Step of Equidistant sampling in world units; 0 uses 1/200 of the diagonal of the
          data's bounding box.
        </Documentation>
        <Hints>
          <PropertyWidgetDecorator type="GenericDecorator" mode="visibility"
                                   property="TetSpanSamplingMode" value="1"/>
        </Hints>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="TetSpanEarlyRayTermination"
                            command="SetEarlyRayTerminationOpacity"
                            number_of_elements="1" default_values="0.99">
        <DoubleRangeDomain name="range" min="0" max="1"/>
        <Documentation>
          A ray stops once its accumulated opacity reaches this value; 1 disables early ray
          termination (exact to the last bit, slower).
        </Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="TetSpanNumberOfThreads" command="SetNumberOfThreads"
                         number_of_elements="1" default_values="0">
        <IntRangeDomain name="range" min="0" max="256"/>
        <Documentation>
          Threads used to render; 0 uses all hardware threads.
        </Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="TetSpanImageSampleDistance" command="SetImageSampleDistance"
                            number_of_elements="1" default_values="1"
                            panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="0.1" max="16"/>
        <Documentation>
          Pixels per ray in each direction for still renders; 1 casts one ray per pixel,
          larger values render a coarser image magnified to the view.
        </Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="TetSpanInteractiveImageSampleDistance"
                            command="SetInteractiveImageSampleDistance"
                            number_of_elements="1" default_values="0"
                            panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="0" max="16"/>
        <Documentation>
          Level of detail while interacting (when ParaView's LOD threshold is reached): 0 shows
          ParaView's LOD geometry as the built-in Volume representation does; a value above 0
          keeps the volume and casts one ray every that many pixels in each direction.
        </Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="TetSpanIntermixGeometry"
                         command="SetIntermixIntersectingGeometry"
                         number_of_elements="1" default_values="1"
                         panel_visibility="advanced">
        <BooleanDomain name="bool"/>
        <Documentation>
          Stop rays at opaque geometry already drawn in the view (surfaces, slices, glyphs
          inside the volume), using the depth buffer.
        </Documentation>
      </IntVectorProperty>
      <StringVectorProperty name="TetSpanLastStatistics" command="GetLastStatisticsAsJSON"
                            information_only="1" number_of_elements="1"
                            panel_visibility="never">
        <SimpleStringInformationHelper/>
        <Documentation>
          Statistics of the last frame as a JSON object (algorithm used, threads, times in
          seconds, pixels, ray segments, intersections, samples, terminated rays, memory,
          whether the frame was aborted). Call UpdatePropertyInformation() first.
        </Documentation>
      </StringVectorProperty>
    </RepresentationProxy>

    <Extension name="UnstructuredGridRepresentation">
      <Documentation>
        Adds the "TetSpan Volume" representation type (TetSpan plugin).
      </Documentation>
      <RepresentationType subproxy="TetSpanVolumeRepresentation" text="TetSpan Volume"/>
      <SubProxy>
        <Proxy name="TetSpanVolumeRepresentation" proxygroup="representations"
               proxyname="TetSpanVolumeRepresentation"/>
        <ShareProperties subproxy="VolumeRepresentation">
          <Exception name="Input"/>
          <Exception name="Visibility"/>
          <Exception name="Representation"/>
          <Exception name="SelectMapper"/>
        </ShareProperties>
        <ExposedProperties>
          <PropertyGroup label="TetSpan">
            <Property name="TetSpanAlgorithm"/>
            <Property name="TetSpanSamplingMode"/>
            <Property name="TetSpanSampleDistance"/>
            <Property name="TetSpanEarlyRayTermination"/>
            <Property name="TetSpanNumberOfThreads"/>
            <Property name="ScalarOpacityUnitDistance"
                      exposed_name="TetSpanScalarOpacityUnitDistance"/>
            <Property name="TetSpanImageSampleDistance"/>
            <Property name="TetSpanInteractiveImageSampleDistance"/>
            <Property name="TetSpanIntermixGeometry"/>
            <Property name="TetSpanLastStatistics"/>
            <Hints>
              <PropertyWidgetDecorator type="GenericDecorator" mode="visibility"
                                       property="Representation" value="TetSpan Volume"/>
            </Hints>
          </PropertyGroup>
        </ExposedProperties>
      </SubProxy>
    </Extension>
  </ProxyGroup>
</ServerManagerConfiguration>
