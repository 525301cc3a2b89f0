# SPDX-FileCopyrightText: HVR developers
# SPDX-License-Identifier: BSD-3-Clause
# The Catalyst adaptor (ParaView 5.11's vtkCPProcessor) and its C++ pipeline.
add_library(hvrCatalyst SHARED hvrCatalystAdaptor.cxx vtkHVRCatalystPipeline.cxx)
target_include_directories(hvrCatalyst PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(hvrCatalyst
  PUBLIC HVR::Filters ParaView::Catalyst
  PRIVATE ParaView::PythonCatalyst MPI::MPI_CXX)
