<!-- SPDX-FileCopyrightText: HVR developers -->
<!-- SPDX-License-Identifier: BSD-3-Clause -->
<!-- The "HVR Volume" representation (vtkHVRVolumeRepresentation) and its place in the
     Representation menu of unstructured grids, image data and structured grids (and of
     multiblocks of those, which ParaView shows with the same representations). The hybrid
     renderer's properties carry an "HVR" prefix in the composite representation, so that they
     cannot clash with another representation's; their defaults are vtkHybridVolumeRenderer's. -->
<ServerManagerConfiguration>
  <ProxyGroup name="representations">
    <RepresentationProxy name="HVRVolumeRepresentation" class="vtkHVRVolumeRepresentation"
                         processes="client|renderserver|dataserver">
      <Documentation>
        Volume rendering with the hybrid scheme, where the data is: each rank renders its own
        piece, nothing is redistributed, and the image is blended over the opaque geometry.
      </Documentation>
      <InputProperty name="Input" command="SetInputConnection">
        <DataTypeDomain name="input_type" composite_data_supported="1">
          <DataType value="vtkDataSet" />
        </DataTypeDomain>
        <InputArrayDomain name="input_array_any" />
      </InputProperty>
      <IntVectorProperty name="Visibility" command="SetVisibility" number_of_elements="1"
                         default_values="1">
        <BooleanDomain name="bool" />
      </IntVectorProperty>
      <IntVectorProperty name="ForceUseCache" command="SetForceUseCache" number_of_elements="1"
                         default_values="0" is_internal="1">
        <BooleanDomain name="bool" />
      </IntVectorProperty>
      <DoubleVectorProperty name="ForcedCacheKey" command="SetForcedCacheKey"
                            number_of_elements="1" default_values="none" is_internal="1">
        <DoubleRangeDomain name="range" />
      </DoubleVectorProperty>
      <StringVectorProperty name="ColorArrayName" command="SetInputArrayToProcess"
                            element_types="0 0 0 0 2" number_of_elements="5"
                            no_custom_default="1">
        <RepresentedArrayListDomain name="array_list" input_domain_name="input_array_any">
          <RequiredProperties>
            <Property name="Input" function="Input" />
          </RequiredProperties>
        </RepresentedArrayListDomain>
        <Documentation>The scalar array rendered, point or cell data.</Documentation>
      </StringVectorProperty>
      <ProxyProperty name="LookupTable" command="SetColor">
        <ProxyGroupDomain name="groups">
          <Group name="transfer_functions" />
        </ProxyGroupDomain>
        <Documentation>The colour map (the Color Map Editor's).</Documentation>
      </ProxyProperty>
      <ProxyProperty name="ScalarOpacityFunction" command="SetScalarOpacity">
        <ProxyGroupDomain name="groups">
          <Group name="piecewise_functions" />
        </ProxyGroupDomain>
        <Documentation>The scalar opacity function (the Color Map Editor's).</Documentation>
      </ProxyProperty>
      <DoubleVectorProperty name="ScalarOpacityUnitDistance"
                            command="SetScalarOpacityUnitDistance" number_of_elements="1"
                            default_values="1">
        <BoundsDomain name="bounds" mode="approximate_cell_length">
          <RequiredProperties>
            <Property name="Input" function="Input" />
          </RequiredProperties>
        </BoundsDomain>
        <Documentation>
          The distance for which the scalar opacity function's opacities hold, as for ParaView's
          Volume (default: the approximate cell length).
        </Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="MapScalars" command="SetMapScalars" number_of_elements="1"
                         default_values="1">
        <BooleanDomain name="bool" />
      </IntVectorProperty>
      <!-- ParaView's volume shading properties, under their names and with their defaults, so
           that the volume representation's Shade, Ambient, Diffuse, Specular and Specular Power
           (shared below) drive this one too. -->
      <IntVectorProperty name="Shade" command="SetShade" number_of_elements="1"
                         default_values="0">
        <BooleanDomain name="bool" />
        <Documentation>
          Gradient-based Blinn-Phong shading with ParaView's default light kit: each cell is lit
          according to the direction of its scalar gradient (two-sided). Off by default.
        </Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="Ambient" command="SetAmbient" number_of_elements="1"
                            default_values="0.0">
        <DoubleRangeDomain name="range" min="0" max="1" />
        <Documentation>Shading: the ambient coefficient. Default 0.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="Diffuse" command="SetDiffuse" number_of_elements="1"
                            default_values="1.0">
        <DoubleRangeDomain name="range" min="0" max="1" />
        <Documentation>Shading: the diffuse coefficient. Default 1.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="Specular" command="SetSpecular" number_of_elements="1"
                            default_values="0.0">
        <DoubleRangeDomain name="range" min="0" max="1" />
        <Documentation>Shading: the specular coefficient. Default 0.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="SpecularPower" command="SetSpecularPower"
                            number_of_elements="1" default_values="100.0">
        <DoubleRangeDomain name="range" min="0" max="100" />
        <Documentation>Shading: the specular exponent. Default 100.</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="HVRSamplesPerRay" label="Samples Per Ray"
                         command="SetSamplesPerRay" number_of_elements="1"
                         default_values="1000">
        <IntRangeDomain name="range" min="1" max="100000" />
        <Documentation>
          Depth samples along every ray over the depth range of the data's bounds, in a still
          render. Default 1000.
        </Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="HVRErrorTarget" label="Error Target"
                            command="SetErrorTarget" number_of_elements="1" default_values="0">
        <DoubleRangeDomain name="range" min="0" max="1" />
        <Documentation>
          An error target instead of a sample count: the root-mean-square error of the image's
          colours over the visible pixels that a frame may have, as a fraction of full
          intensity (0.0039 is one 8-bit step, 1/255). Above 0, each frame first renders a few
          small pilot images to estimate how its error falls with the samples per ray, then
          takes the fewest samples per ray that meet the target, or integrates exactly where
          that is estimated faster (or the target is below 0.02/255), and Samples Per Ray is not
          used. The pilots add to the render time. Default 0: Samples Per Ray decides.
          Interactive renders take Samples Per Ray reduced as before, without pilots.
        </Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="HVRMode" label="Mode" command="SetMode" number_of_elements="1"
                         default_values="2">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Object order" />
          <Entry value="1" text="Image order" />
          <Entry value="2" text="Hybrid" />
        </EnumerationDomain>
        <Documentation>
          Object order, image order, or hybrid (default): small cells in object order, large
          cells in image order.
        </Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="HVRSmallCellThreshold" label="Small Cell Threshold"
                            command="SetSmallCellThreshold" number_of_elements="1"
                            default_values="0">
        <DoubleRangeDomain name="range" min="0" />
        <Documentation>
          In hybrid mode, cells with fewer estimated samples are small. Default 0: automatic, chosen
          for each frame by a cost model of each rank's object-order work and each tile's
          image-order work.
        </Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="HVRDevice" label="Device" command="SetDevice"
                         number_of_elements="1" default_values="0">
        <EnumerationDomain name="enum">
          <Entry value="0" text="TBB" />
          <Entry value="1" text="Serial" />
        </EnumerationDomain>
        <Documentation>Device adapter the kernels run on. Default TBB.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="HVRNumberOfThreads" label="Number Of Threads"
                         command="SetNumberOfThreads" number_of_elements="1"
                         default_values="0">
        <IntRangeDomain name="range" min="0" max="4096" />
        <Documentation>Threads per rank for the TBB device. Default 0: all.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="HVRInteractiveImageReduction" label="Interactive Image Reduction"
                         command="SetInteractiveImageReduction" number_of_elements="1"
                         default_values="2">
        <IntRangeDomain name="range" min="1" max="64" />
        <Documentation>
          While the user interacts, the image's width and height are divided by this. Default 2.
        </Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="HVRInteractiveSampleReduction"
                         label="Interactive Sample Reduction"
                         command="SetInteractiveSampleReduction" number_of_elements="1"
                         default_values="4">
        <IntRangeDomain name="range" min="1" max="1000" />
        <Documentation>
          While the user interacts, the samples per ray are divided by this. Default 4.
        </Documentation>
      </IntVectorProperty>
    </RepresentationProxy>

    <Extension name="UnstructuredGridRepresentation">
      <Documentation>Adds HVR Volume to the Representation menu.</Documentation>
      <RepresentationType subproxy="HVRVolumeRepresentation" text="HVR Volume" />
      <SubProxy>
        <Proxy name="HVRVolumeRepresentation" proxygroup="representations"
               proxyname="HVRVolumeRepresentation" />
        <!-- The colour map, array, Map Scalars from the surface; the scalar opacity function
             and Scalar Opacity Unit Distance from the native volume: one value for both. -->
        <ShareProperties subproxy="SurfaceRepresentation">
          <Exception name="Input" />
          <Exception name="Visibility" />
        </ShareProperties>
        <ShareProperties subproxy="VolumeRepresentation">
          <Exception name="Input" />
          <Exception name="Visibility" />
        </ShareProperties>
        <ExposedProperties>
          <PropertyGroup label="HVR Volume">
            <!-- Shade: ParaView 5.11's unstructured and structured grid representations have
                 none (their Volume does not shade); on image data the Volume's Shade, shared
                 above, is the one in the panel. Ambient, Diffuse, Specular and Specular Power
                 are the Lighting group's, shared from the surface. -->
            <Property name="Shade" />
            <Property name="HVRSamplesPerRay" panel_visibility="advanced" />
            <Property name="HVRErrorTarget" panel_visibility="advanced" />
            <Property name="HVRMode" panel_visibility="advanced" />
            <Property name="HVRSmallCellThreshold" panel_visibility="advanced" />
            <Property name="HVRDevice" panel_visibility="advanced" />
            <Property name="HVRNumberOfThreads" panel_visibility="advanced" />
            <Property name="HVRInteractiveImageReduction" panel_visibility="advanced" />
            <Property name="HVRInteractiveSampleReduction" panel_visibility="advanced" />
            <Hints>
              <PropertyWidgetDecorator type="GenericDecorator" mode="visibility"
                                       property="Representation" value="HVR Volume" />
            </Hints>
          </PropertyGroup>
        </ExposedProperties>
      </SubProxy>
    </Extension>

    <Extension name="UniformGridRepresentation">
      <Documentation>Adds HVR Volume to the Representation menu.</Documentation>
      <RepresentationType subproxy="HVRVolumeRepresentation" text="HVR Volume" />
      <SubProxy>
        <Proxy name="HVRVolumeRepresentation" proxygroup="representations"
               proxyname="HVRVolumeRepresentation" />
        <!-- The colour map, array, Map Scalars from the surface; the scalar opacity function
             and Scalar Opacity Unit Distance from the native volume: one value for both. -->
        <ShareProperties subproxy="SurfaceRepresentation">
          <Exception name="Input" />
          <Exception name="Visibility" />
        </ShareProperties>
        <ShareProperties subproxy="VolumeRepresentation">
          <Exception name="Input" />
          <Exception name="Visibility" />
        </ShareProperties>
        <ExposedProperties>
          <PropertyGroup label="HVR Volume">
            <Property name="HVRSamplesPerRay" panel_visibility="advanced" />
            <Property name="HVRErrorTarget" panel_visibility="advanced" />
            <Property name="HVRMode" panel_visibility="advanced" />
            <Property name="HVRSmallCellThreshold" panel_visibility="advanced" />
            <Property name="HVRDevice" panel_visibility="advanced" />
            <Property name="HVRNumberOfThreads" panel_visibility="advanced" />
            <Property name="HVRInteractiveImageReduction" panel_visibility="advanced" />
            <Property name="HVRInteractiveSampleReduction" panel_visibility="advanced" />
            <Hints>
              <PropertyWidgetDecorator type="GenericDecorator" mode="visibility"
                                       property="Representation" value="HVR Volume" />
            </Hints>
          </PropertyGroup>
        </ExposedProperties>
      </SubProxy>
    </Extension>

    <Extension name="StructuredGridRepresentation">
      <Documentation>Adds HVR Volume to the Representation menu.</Documentation>
      <RepresentationType subproxy="HVRVolumeRepresentation" text="HVR Volume" />
      <SubProxy>
        <Proxy name="HVRVolumeRepresentation" proxygroup="representations"
               proxyname="HVRVolumeRepresentation" />
        <!-- The colour map, array, Map Scalars from the surface; the scalar opacity function
             and Scalar Opacity Unit Distance from the native volume: one value for both. -->
        <ShareProperties subproxy="SurfaceRepresentation">
          <Exception name="Input" />
          <Exception name="Visibility" />
        </ShareProperties>
        <ShareProperties subproxy="VolumeRepresentation">
          <Exception name="Input" />
          <Exception name="Visibility" />
        </ShareProperties>
        <ExposedProperties>
          <PropertyGroup label="HVR Volume">
            <!-- Shade: ParaView 5.11's unstructured and structured grid representations have
                 none (their Volume does not shade); on image data the Volume's Shade, shared
                 above, is the one in the panel. Ambient, Diffuse, Specular and Specular Power
                 are the Lighting group's, shared from the surface. -->
            <Property name="Shade" />
            <Property name="HVRSamplesPerRay" panel_visibility="advanced" />
            <Property name="HVRErrorTarget" panel_visibility="advanced" />
            <Property name="HVRMode" panel_visibility="advanced" />
            <Property name="HVRSmallCellThreshold" panel_visibility="advanced" />
            <Property name="HVRDevice" panel_visibility="advanced" />
            <Property name="HVRNumberOfThreads" panel_visibility="advanced" />
            <Property name="HVRInteractiveImageReduction" panel_visibility="advanced" />
            <Property name="HVRInteractiveSampleReduction" panel_visibility="advanced" />
            <Hints>
              <PropertyWidgetDecorator type="GenericDecorator" mode="visibility"
                                       property="Representation" value="HVR Volume" />
            </Hints>
          </PropertyGroup>
        </ExposedProperties>
      </SubProxy>
    </Extension>
  </ProxyGroup>
</ServerManagerConfiguration>
