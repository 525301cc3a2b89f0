# SPDX-FileCopyrightText: HVR developers
# SPDX-License-Identifier: BSD-3-Clause
add_library(hvrXMLReparseFix SHARED xmlfix/hvrXMLReparseFix.c)
target_link_libraries(hvrXMLReparseFix PRIVATE ${CMAKE_DL_LIBS})

add_library(hvrInput STATIC hvrInput.cxx hvrRefine.cxx hvrRenderOptions.cxx)
target_compile_definitions(hvrInput PRIVATE HVR_DATA_DIR="${HVR_DATA_DIR}")
target_include_directories(hvrInput PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(hvrInput PUBLIC HVR::Filters VTK::IOImage VTK::IOXML VTK::IOExodus
  VTK::IOLegacy VTK::FiltersExtraction VTK::ImagingCore)

add_executable(hvr-render hvr-render.cxx)
# hvrXMLReparseFix first, so its expat wrappers come before libexpat in symbol lookup.
target_link_libraries(hvr-render PRIVATE hvrXMLReparseFix hvrInput VTK::ParallelMPI VTK::IOImage
  MPI::MPI_CXX)
target_link_options(hvr-render PRIVATE "LINKER:--no-as-needed")
target_compile_definitions(hvr-render PRIVATE HVR_DATA_DIR="${HVR_DATA_DIR}")
vtk_module_autoinit(TARGETS hvr-render hvrInput MODULES VTK::IOImage VTK::IOXML VTK::IOExodus
  VTK::IOLegacy VTK::ParallelMPI)

# hvr-scale: the virtual ranks priced by a network model (make bench-scale).
add_library(hvrScaleModel STATIC hvrScaleModel.cxx)
target_include_directories(hvrScaleModel PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(hvrScaleModel PUBLIC hvrWorklets)
add_executable(hvr-scale hvr-scale.cxx)
target_link_libraries(hvr-scale PRIVATE hvrXMLReparseFix hvrInput hvrScaleModel VTK::ParallelMPI)
target_link_options(hvr-scale PRIVATE "LINKER:--no-as-needed")
target_compile_definitions(hvr-scale PRIVATE HVR_DATA_DIR="${HVR_DATA_DIR}")
vtk_module_autoinit(TARGETS hvr-scale MODULES VTK::IOImage VTK::IOXML VTK::IOExodus
  VTK::IOLegacy)

# The exact reference (hvrReference.h) and the closed-form cases (hvrAccuracyCase.h): their own
# ray casting and integration, sharing with the renderer only the scene types of worklets/.
add_library(hvrReference STATIC hvrReference.cxx hvrAccuracyCase.cxx)
target_include_directories(hvrReference PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
find_package(Threads REQUIRED)
target_link_libraries(hvrReference PUBLIC hvrWorklets Threads::Threads)

add_executable(hvr-reference hvr-reference.cxx)
target_link_libraries(hvr-reference PRIVATE hvrXMLReparseFix hvrInput hvrReference VTK::IOXML)
target_link_options(hvr-reference PRIVATE "LINKER:--no-as-needed")
target_compile_definitions(hvr-reference PRIVATE HVR_DATA_DIR="${HVR_DATA_DIR}")
vtk_module_autoinit(TARGETS hvr-reference MODULES VTK::IOImage VTK::IOXML VTK::IOExodus
  VTK::IOLegacy)

# hvr-tetrahedra: the tetrahedra hvr-render renders, as a .vtu for other renderers (make
# bench-peers gives ParaView's volume mappers the same cells).
add_executable(hvr-tetrahedra hvr-tetrahedra.cxx)
target_link_libraries(hvr-tetrahedra PRIVATE hvrXMLReparseFix hvrInput VTK::IOXML)
target_link_options(hvr-tetrahedra PRIVATE "LINKER:--no-as-needed")
target_compile_definitions(hvr-tetrahedra PRIVATE HVR_DATA_DIR="${HVR_DATA_DIR}")
vtk_module_autoinit(TARGETS hvr-tetrahedra MODULES VTK::IOImage VTK::IOXML VTK::IOExodus
  VTK::IOLegacy)

add_executable(hvr-bench-core hvr-bench-core.cxx)
target_link_libraries(hvr-bench-core PRIVATE hvrInput)
target_compile_definitions(hvr-bench-core PRIVATE HVR_DATA_DIR="${HVR_DATA_DIR}")
# Its breakdown runs the sampling worklets itself, built as the renderer builds them
# (worklets/CMakeLists.txt), so that it times the same code.
set_source_files_properties(hvr-bench-core.cxx PROPERTIES COMPILE_OPTIONS "-fno-trapping-math")

add_executable(hvr-bench-threshold hvr-bench-threshold.cxx)
target_link_libraries(hvr-bench-threshold PRIVATE hvrInput VTK::ParallelMPI MPI::MPI_CXX)
target_compile_definitions(hvr-bench-threshold PRIVATE HVR_DATA_DIR="${HVR_DATA_DIR}")

# The in situ mini-app, with the Catalyst adaptor and without Catalyst at all.
foreach (catalyst IN ITEMS 1 0)
  if (catalyst)
    if (NOT HVR_ENABLE_CATALYST)
      continue ()
    endif ()
    set(target hvr-miniapp)
  else ()
    set(target hvr-miniapp-nocatalyst)
  endif ()
  add_executable(${target} catalyst/hvr-miniapp.cxx)
  target_include_directories(${target} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${target} PRIVATE hvrXMLReparseFix HVR::Filters VTK::CommonDataModel
    VTK::ParallelMPI VTK::IOParallelXML MPI::MPI_CXX)
  target_link_options(${target} PRIVATE "LINKER:--no-as-needed")
  target_compile_definitions(${target} PRIVATE HVR_MINIAPP_CATALYST=${catalyst}
    HVR_MINIAPP_SCRIPT="${CMAKE_CURRENT_SOURCE_DIR}/catalyst/hvr_catalyst.py")
  if (catalyst)
    target_link_libraries(${target} PRIVATE hvrCatalyst)
  endif ()
  vtk_module_autoinit(TARGETS ${target} MODULES VTK::IOParallelXML VTK::ParallelMPI)
endforeach ()
