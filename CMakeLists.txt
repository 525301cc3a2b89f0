# SPDX-FileCopyrightText: HVR developers
# SPDX-License-Identifier: BSD-3-Clause
cmake_minimum_required(VERSION 3.16)
project(HVR VERSION 0.1 LANGUAGES C CXX)
include(GNUInstallDirs)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if (NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif ()
# The sample ownership test relies on every cell evaluating a sample's position with the same
# operations; contraction into FMA in some inlining contexts and not others would break that.
add_compile_options($<$<COMPILE_LANGUAGE:CXX>:-ffp-contract=off>)
set(BUILD_SHARED_LIBS ON) # vtk_module_build makes static modules otherwise

find_package(ParaView REQUIRED)
find_package(TBB REQUIRED)
find_package(MPI REQUIRED COMPONENTS C CXX)
find_package(GTest REQUIRED)

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_BINDIR}")
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR}")
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR}")
set(HVR_DATA_DIR "${PROJECT_SOURCE_DIR}/.cache/data" CACHE PATH "where scripts/fetch-data.sh puts the data")

add_subdirectory(worklets)

vtk_module_scan(
  MODULE_FILES "${CMAKE_CURRENT_SOURCE_DIR}/filters/vtk.module"
  REQUEST_MODULES HVR::Filters
  PROVIDES_MODULES hvr_modules
  ENABLE_TESTS OFF)
vtk_module_build(
  MODULES ${hvr_modules}
  PACKAGE HVR
  INSTALL_EXPORT HVR
  INSTALL_HEADERS OFF
  CMAKE_DESTINATION "${CMAKE_INSTALL_LIBDIR}/cmake/hvr")

paraview_plugin_scan(
  PLUGIN_FILES "${CMAKE_CURRENT_SOURCE_DIR}/plugin/paraview.plugin"
  PROVIDES_PLUGINS hvr_plugins
  ENABLE_BY_DEFAULT ON)
paraview_plugin_build(
  PLUGINS ${hvr_plugins}
  TARGET HVR::Plugins
  RUNTIME_DESTINATION "${CMAKE_INSTALL_BINDIR}"
  LIBRARY_DESTINATION "${CMAKE_INSTALL_LIBDIR}"
  LIBRARY_SUBDIRECTORY "paraview-${ParaView_VERSION_MAJOR}.${ParaView_VERSION_MINOR}/plugins")
set(HVR_PLUGIN_PATH "${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR}/paraview-${ParaView_VERSION_MAJOR}.${ParaView_VERSION_MINOR}/plugins/HVRPlugin/HVRPlugin.so")

option(HVR_ENABLE_CATALYST "build the Catalyst adaptor and the mini-app that uses it" ON)
if (HVR_ENABLE_CATALYST)
  add_subdirectory(plugin/catalyst)
endif ()

enable_testing()
include(GoogleTest)
add_subdirectory(examples)
add_subdirectory(tests)
