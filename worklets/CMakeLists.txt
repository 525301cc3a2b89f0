# SPDX-FileCopyrightText: HVR developers
# SPDX-License-Identifier: BSD-3-Clause
# The kernels and their device layer: C++ and TBB only.
add_library(hvrWorklets STATIC
  hvr/device/Device.cxx
  hvr/AssessCells.cxx
  hvr/Composite.cxx
  hvr/CullOccluded.cxx
  hvr/Decomposition.cxx
  hvr/ErrorEstimate.cxx
  hvr/Exchange.cxx
  hvr/Gather.cxx
  hvr/ImageTiling.cxx
  hvr/NodeExchange.cxx
  hvr/PhaseTimer.cxx
  hvr/Render.cxx
  hvr/SampleCells.cxx
  hvr/SampleLattice.cxx
  hvr/Shading.cxx
  hvr/ThresholdModel.cxx
  hvr/CostFit.cxx
  hvr/TileWork.cxx
  hvr/TetMesh.cxx
  hvr/TransferFunction.cxx
  hvr/VirtualRanks.cxx)
target_include_directories(hvrWorklets PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(hvrWorklets PUBLIC TBB::tbb)
set_target_properties(hvrWorklets PROPERTIES POSITION_INDEPENDENT_CODE ON)
# The kernels raise and test no floating-point exceptions; without this, GCC keeps the float
# comparisons of the sampling and compositing loops as branches, and those loops do not
# vectorise. It changes no value (no reassociation, no contraction).
set_source_files_properties(hvr/SampleCells.cxx hvr/CullOccluded.cxx
  PROPERTIES COMPILE_OPTIONS "-fno-trapping-math")
