# SPDX-FileCopyrightText: HVR developers
# SPDX-License-Identifier: BSD-3-Clause
# The ParaView plugin: the filter's server-manager proxy, and a Python helper module embedded in
# the plugin (importable as `hvr_paraview` once the plugin is loaded).
paraview_add_plugin(HVRPlugin
  REQUIRED_ON_SERVER
  VERSION "${PROJECT_VERSION}"
  MODULES HVR::Filters
  SERVER_MANAGER_XML HVRFilters.xml
  PYTHON_MODULES hvr_paraview.py)
