<!-- SPDX-FileCopyrightText: HVR developers -->
<!-- SPDX-License-Identifier: BSD-3-Clause -->
<!-- The server-manager interface of vtkHybridVolumeRenderer. Every property's command is the
     setter of the same name and its default_values is the C++ default (tests/plugin checks
     both); in ParaView, domains then choose the data's defaults as for ParaView's own volumes:
     the array's transfer functions and the Scalar Opacity Unit Distance. -->
<ServerManagerConfiguration>
  <ProxyGroup name="filters">
    <SourceProxy name="HybridVolumeRenderer" class="vtkHybridVolumeRenderer"
                 label="Hybrid Volume Renderer">
      <Documentation
        short_help="Ray-cast volume rendering of unstructured and structured grids, distributed over the server's ranks."
        long_help="Ray-cast volume rendering of unstructured and structured grids, distributed over the server's ranks, into an image.">
        Renders the input volume into an RGBA image with the hybrid scheme of Binyahib et al.:
        each rank samples its small cells in object order into partial composites, sends the
        partial composites and its large cells to the ranks that own the image tiles they
        fall in (direct send), samples the large cells it received in image order over its
        tile, composites its tile, and rank 0 gathers the image. The output is a 2D image on
        rank 0 with point arrays "RGBA" (unsigned char) and "RGBAFloat"; its field data holds
        the per-rank, per-phase timing table and the load imbalance of every phase. Show it
        in a render view with Map Scalars off, or save it with Save Data as PNG.
      </Documentation>

      <InputProperty name="Input" command="SetInputConnection">
        <ProxyGroupDomain name="groups">
          <Group name="sources" />
          <Group name="filters" />
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type" composite_data_supported="1">
          <DataType value="vtkUnstructuredGridBase" />
          <DataType value="vtkImageData" />
          <DataType value="vtkRectilinearGrid" />
          <DataType value="vtkStructuredGrid" />
        </DataTypeDomain>
        <InputArrayDomain name="input_array" attribute_type="any" number_of_components="1" />
        <Documentation>
          The volume: an unstructured grid (tetrahedra; hexahedra, voxels, wedges and pyramids
          are split into tetrahedra), an image, rectilinear or structured grid, or a
          multiblock / partitioned data set of those. Each rank renders the blocks it holds.
        </Documentation>
      </InputProperty>

      <StringVectorProperty name="SelectInputScalars" label="Scalars"
                            command="SetInputArrayToProcess" number_of_elements="5"
                            element_types="int int int int str" animateable="0">
        <ArrayListDomain name="array_list" attribute_type="Scalars"
                         input_domain_name="input_array">
          <RequiredProperties>
            <Property name="Input" function="Input" />
          </RequiredProperties>
        </ArrayListDomain>
        <Documentation>
          The scalar array to render, point or cell data, one component.
        </Documentation>
      </StringVectorProperty>

      <IntVectorProperty name="Mode" command="SetMode" number_of_elements="1" default_values="2"
                         panel_visibility="advanced">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Object order" />
          <Entry value="1" text="Image order" />
          <Entry value="2" text="Hybrid" />
        </EnumerationDomain>
        <Documentation>
          Object order: every cell is sampled by the rank that holds it and only partial
          composites move. Image order: every cell is sent to the ranks whose image tiles it
          covers. Hybrid (default): cells with fewer estimated samples than the small-cell
          threshold are sampled in object order, the others in image order.
        </Documentation>
      </IntVectorProperty>

      <DoubleVectorProperty name="SmallCellThreshold" command="SetSmallCellThreshold"
                            panel_visibility="advanced"
                            number_of_elements="1" default_values="0">
        <DoubleRangeDomain name="range" min="0" />
        <Documentation>
          In hybrid mode, a cell whose estimated samples (pixels covered times depth samples
          overlapped) are fewer than this is small. Default 0: automatic, chosen for each frame
          by a cost model of each rank's object-order work and each tile's image-order work.
        </Documentation>
      </DoubleVectorProperty>

      <IntVectorProperty name="SamplesPerRay" command="SetSamplesPerRay" number_of_elements="1"
                         default_values="1000">
        <IntRangeDomain name="range" min="1" max="100000" />
        <Documentation>
          Depth samples along every ray over the depth range of the data's bounds. Default 1000.
        </Documentation>
      </IntVectorProperty>

      <IntVectorProperty name="IntegrationMode" command="SetIntegrationMode"
                         number_of_elements="1" default_values="0">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Sampled" />
          <Entry value="1" text="Exact" />
        </EnumerationDomain>
        <Documentation>
          Sampled (default): each ray is sampled SamplesPerRay times; more samples, less error
          and more time. Exact: the light along each ray is integrated exactly through every
          tetrahedron it crosses, with no sampling error whatever SamplesPerRay says; it costs
          about as much as a few thousand samples per ray (docs/accuracy.md).
        </Documentation>
      </IntVectorProperty>

      <DoubleVectorProperty name="ErrorTarget" label="Error Target" command="SetErrorTarget"
                            number_of_elements="1" default_values="0"
                            panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="0" max="1" />
        <Documentation>
          An error target instead of a sample count: the root-mean-square error of the image's
          colours over the visible pixels that a frame may have, as a fraction of full
          intensity (0.0039 is one 8-bit step, 1/255). Above 0, each frame first renders a few
          small pilot images to estimate how its error falls with the samples per ray, then
          takes the fewest samples per ray that meet the target, or integrates exactly where
          that is estimated faster (or the target is below 0.02/255), and Samples Per Ray is not
          used. The pilots add to the render time. Default 0: Samples Per Ray decides.
          With Exact integration it is not used. docs/accuracy.md compares the estimate with the
          measured error.
        </Documentation>
      </DoubleVectorProperty>

      <IntVectorProperty name="EarlyRayTermination" command="SetEarlyRayTermination"
                         number_of_elements="1" default_values="2">
        <EnumerationDomain name="enum">
          <Entry value="2" text="Auto" />
          <Entry value="1" text="On" />
          <Entry value="0" text="Off" />
        </EnumerationDomain>
        <Documentation>
          Stops each ray once the opacity along it passes 1 - 1e-4, so opaque data renders
          faster (the nearly-opaque preset several times faster than the almost-transparent
          one). The image changes by at most 1e-4 of full scale in each channel, below one level
          of an 8-bit image. Applies to both integration modes, Sampled and Exact. Auto
          (default): on when the transfer function is opaque enough for some ray to reach that
          opacity within the data, off otherwise, so that a transparent scene renders exactly as
          with Off, in the same time. On and Off force it.
        </Documentation>
      </IntVectorProperty>

      <IntVectorProperty name="Shade" command="SetShade" number_of_elements="1"
                         default_values="0">
        <BooleanDomain name="bool" />
        <Documentation>
          Gradient-based Blinn-Phong shading, as the Shade of ParaView's Volume representation:
          each cell is lit according to the direction of the scalar's gradient in it, so the
          surfaces inside the volume show their shape. A sample of colour c becomes
          (Ambient + Diffuse x light) c + Specular x highlight, with two-sided lighting; a cell
          of constant scalar has no gradient and keeps Ambient x c. Works with both integration
          modes. Off by default: the image is then exactly the unshaded one.
        </Documentation>
      </IntVectorProperty>

      <DoubleVectorProperty name="Ambient" command="SetAmbient" number_of_elements="1"
                            default_values="0">
        <DoubleRangeDomain name="range" min="0" max="1" />
        <Documentation>Shading: the ambient coefficient (default 0, as ParaView's).</Documentation>
      </DoubleVectorProperty>

      <DoubleVectorProperty name="Diffuse" command="SetDiffuse" number_of_elements="1"
                            default_values="1">
        <DoubleRangeDomain name="range" min="0" max="1" />
        <Documentation>Shading: the diffuse coefficient (default 1, as ParaView's).</Documentation>
      </DoubleVectorProperty>

      <DoubleVectorProperty name="Specular" command="SetSpecular" number_of_elements="1"
                            default_values="0">
        <DoubleRangeDomain name="range" min="0" max="1" />
        <Documentation>Shading: the specular coefficient (default 0, as ParaView's).</Documentation>
      </DoubleVectorProperty>

      <DoubleVectorProperty name="SpecularPower" command="SetSpecularPower"
                            number_of_elements="1" default_values="100">
        <DoubleRangeDomain name="range" min="0" max="100" />
        <Documentation>
          Shading: the specular exponent; higher, smaller highlights (default 100, as ParaView's).
        </Documentation>
      </DoubleVectorProperty>

      <IntVectorProperty name="UseLightKit" label="Light Kit" command="SetUseLightKit"
                         number_of_elements="1" default_values="1">
        <BooleanDomain name="bool" />
        <Documentation>
          Shading: light with ParaView's default light kit (key, fill, two back lights and a
          headlight, as the render view's Light Kit), or, off, with one white light at the eye.
          On by default.
        </Documentation>
      </IntVectorProperty>

      <IntVectorProperty name="ImageSize" command="SetImageSize" number_of_elements="2"
                         default_values="512 512">
        <IntRangeDomain name="range" min="1 1" />
        <Documentation>
          Width and height of the output image in pixels. Default 512 x 512.
        </Documentation>
      </IntVectorProperty>

      <IntVectorProperty name="CameraMode" command="SetCameraMode" number_of_elements="1"
                         default_values="2">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Explicit" />
          <Entry value="1" text="Zoom out" />
          <Entry value="2" text="Mid zoom" />
          <Entry value="3" text="Zoom in" />
          <Entry value="4" text="Inside" />
        </EnumerationDomain>
        <Documentation>
          Explicit uses the camera properties below (in pvpython,
          hvr_paraview.CopyViewCamera(filter, view) copies a render view's camera and selects
          Explicit). The others are the paper's presets computed from the data bounds; Inside
          puts the camera in the data. Default Mid zoom.
        </Documentation>
      </IntVectorProperty>

      <DoubleVectorProperty name="CameraPosition" command="SetCameraPosition"
                            number_of_elements="3" default_values="0 0 1">
        <Documentation>Explicit camera: position. Default (0, 0, 1).</Documentation>
        <Hints>
          <PropertyWidgetDecorator type="GenericDecorator" mode="visibility"
                                   property="CameraMode" value="0" />
        </Hints>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="CameraFocalPoint" command="SetCameraFocalPoint"
                            number_of_elements="3" default_values="0 0 0">
        <Documentation>Explicit camera: focal point. Default (0, 0, 0).</Documentation>
        <Hints>
          <PropertyWidgetDecorator type="GenericDecorator" mode="visibility"
                                   property="CameraMode" value="0" />
        </Hints>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="CameraViewUp" command="SetCameraViewUp"
                            number_of_elements="3" default_values="0 1 0">
        <Documentation>Explicit camera: view up. Default (0, 1, 0).</Documentation>
        <Hints>
          <PropertyWidgetDecorator type="GenericDecorator" mode="visibility"
                                   property="CameraMode" value="0" />
        </Hints>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="CameraViewAngle" command="SetCameraViewAngle"
                            number_of_elements="1" default_values="30">
        <DoubleRangeDomain name="range" min="0.01" max="179" />
        <Documentation>
          Vertical view angle in degrees, as vtkCamera's, for every camera mode. Default 30.
        </Documentation>
      </DoubleVectorProperty>

      <!-- Both functions default to the selected array's own (the ones the colour map editor
           edits), ranged to its data, through HVRArrayTransferFunctionDomain
           (plugin/representation/vtkSMHVRArrayTransferFunctionDomain). -->
      <ProxyProperty name="ColorTransferFunction" command="SetColorTransferFunction"
                     panel_widget="proxy_editor">
        <ProxyGroupDomain name="groups">
          <Group name="lookup_tables" />
        </ProxyGroupDomain>
        <HVRArrayTransferFunctionDomain name="array_function" function="color">
          <RequiredProperties>
            <Property name="Input" function="Input" />
            <Property name="SelectInputScalars" function="ArraySelection" />
          </RequiredProperties>
        </HVRArrayTransferFunctionDomain>
        <Documentation>
          The colour map. Default: the scalar array's own (GetColorTransferFunction('name') in
          pvpython), ranged to its data, edited in ParaView's colour map editor;
          hvr_paraview.UseArrayTransferFunction(filter) sets both functions again after the
          array changes. When none, Color Map Preset File or Cool to Warm.
        </Documentation>
      </ProxyProperty>

      <ProxyProperty name="ScalarOpacityFunction" command="SetScalarOpacity"
                     panel_widget="transfer_function_editor">
        <ProxyGroupDomain name="groups">
          <Group name="piecewise_functions" />
        </ProxyGroupDomain>
        <HVRArrayTransferFunctionDomain name="array_function" function="opacity">
          <RequiredProperties>
            <Property name="Input" function="Input" />
            <Property name="SelectInputScalars" function="ArraySelection" />
          </RequiredProperties>
        </HVRArrayTransferFunctionDomain>
        <Documentation>
          The opacity function. Default: the scalar array's own
          (GetOpacityTransferFunction('name')), ranged to its data, edited in ParaView's colour
          map editor. When none, the Opacity Preset.
        </Documentation>
      </ProxyProperty>

      <IntVectorProperty name="OpacityPreset" command="SetOpacityPreset"
                         panel_visibility="advanced" number_of_elements="1"
                         default_values="2">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Almost transparent" />
          <Entry value="1" text="Light" />
          <Entry value="2" text="Middle" />
          <Entry value="3" text="Dense" />
          <Entry value="4" text="Nearly opaque" />
        </EnumerationDomain>
        <Documentation>
          The paper's five opacity settings, used when no opacity function is set. Default
          Middle.
        </Documentation>
      </IntVectorProperty>

      <StringVectorProperty name="ColorMapPresetFile" command="SetColorMapPresetFile"
                            number_of_elements="1" default_values="">
        <FileListDomain name="files" />
        <Hints>
          <FileChooser extensions="json" file_description="ParaView colour map preset" />
        </Hints>
        <Documentation>
          A colour-map preset JSON file as ParaView's Export preset writes it, stretched to the
          data range; used when no colour transfer function is set. Default none.
        </Documentation>
      </StringVectorProperty>

      <DoubleVectorProperty name="OpacityUnitDistance" command="SetOpacityUnitDistance"
                            number_of_elements="1" default_values="0">
        <DoubleRangeDomain name="range" min="0" />
        <!-- ParaView's default for a volume's Scalar Opacity Unit Distance. -->
        <BoundsDomain name="bounds" mode="approximate_cell_length">
          <RequiredProperties>
            <Property name="Input" function="Input" />
          </RequiredProperties>
        </BoundsDomain>
        <Documentation>
          The sample spacing for which the opacities hold, as a volume's Scalar Opacity Unit
          Distance. Default: ParaView's default for a volume, the input bounds' diagonal / the
          cube root of its number of cells. 0: the bounds' diagonal / 500.
        </Documentation>
      </DoubleVectorProperty>

      <IntVectorProperty name="Device" command="SetDevice" panel_visibility="advanced"
                         number_of_elements="1"
                         default_values="0">
        <EnumerationDomain name="enum">
          <Entry value="0" text="TBB" />
          <Entry value="1" text="Serial" />
        </EnumerationDomain>
        <Documentation>Device adapter the kernels run on. Default TBB.</Documentation>
      </IntVectorProperty>

      <IntVectorProperty name="NumberOfThreads" command="SetNumberOfThreads"
                         panel_visibility="advanced"
                         number_of_elements="1" default_values="0">
        <IntRangeDomain name="range" min="0" max="4096" />
        <Documentation>Threads per rank for the TBB device. Default 0: all.</Documentation>
      </IntVectorProperty>

      <DoubleVectorProperty name="Background" command="SetBackground" number_of_elements="4"
                            default_values="0 0 0 0">
        <DoubleRangeDomain name="range" min="0 0 0 0" max="1 1 1 1" />
        <Documentation>
          Colour and opacity behind the volume, composited last. Default transparent, so that
          the image is the volume alone.
        </Documentation>
      </DoubleVectorProperty>

      <IntVectorProperty name="TileSizing" command="SetTileSizing" number_of_elements="1"
                         default_values="1" panel_visibility="advanced">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Equal" />
          <Entry value="1" text="By work" />
        </EnumerationDomain>
        <Documentation>
          How the image is cut into one tile per rank for image-order sampling and compositing.
          By work (default): for each frame, tiles of about equal estimated work, smaller for
          the ranks with more object-order work of their own, so the ranks finish together
          where the data covers the image unevenly. Equal: equal rectangles, as in the paper.
          The image is the same either way.
        </Documentation>
      </IntVectorProperty>

      <DoubleVectorProperty name="MemoryLimit" command="SetMemoryLimit" number_of_elements="1"
                            default_values="0" panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="0" />
        <Documentation>
          The memory each rank may use for the render's image, tiles and partial composites, in
          megabytes; a render estimated above it fails on every rank before allocating.
          Default 0: the memory available on the machine.
        </Documentation>
      </DoubleVectorProperty>

      <Hints>
        <ShowInMenu category="Volume" />
        <!-- The image is shown as a slice of its RGBA (ParaView then shows the colours when Map
             Scalars is off; see docs/user-guide.md). -->
        <RepresentationType view="RenderView" type="Slice" />
      </Hints>
    </SourceProxy>
  </ProxyGroup>
</ServerManagerConfiguration>
