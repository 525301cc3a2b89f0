# SPDX-FileCopyrightText: HVR developers
# SPDX-License-Identifier: BSD-3-Clause
add_executable(UnitTestWorklets worklets/UnitTestRenderer.cxx worklets/UnitTestImageTiling.cxx
  worklets/UnitTestExactIntegration.cxx worklets/UnitTestHardCases.cxx worklets/UnitTestEffects.cxx
  worklets/UnitTestDevice.cxx
  worklets/UnitTestCostFit.cxx worklets/UnitTestOcclusionCulling.cxx worklets/UnitTestNodeExchange.cxx)
target_link_libraries(UnitTestWorklets PRIVATE hvrWorklets GTest::gtest_main)
gtest_discover_tests(UnitTestWorklets DISCOVERY_TIMEOUT 60 TEST_PREFIX "UnitTestWorklets.")

add_executable(UnitTestFilter filters/UnitTestFilter.cxx)
target_link_libraries(UnitTestFilter PRIVATE hvrXMLReparseFix hvrInput GTest::gtest_main)
target_link_options(UnitTestFilter PRIVATE "LINKER:--no-as-needed")
target_compile_definitions(UnitTestFilter PRIVATE HVR_DATA_DIR="${HVR_DATA_DIR}")
target_include_directories(UnitTestFilter PRIVATE filters)
gtest_discover_tests(UnitTestFilter DISCOVERY_TIMEOUT 60 TEST_PREFIX "UnitTestFilter.")

add_executable(TestDistributed filters/TestDistributed.cxx)
target_link_libraries(TestDistributed PRIVATE hvrXMLReparseFix hvrInput VTK::ParallelMPI GTest::gtest)
target_link_options(TestDistributed PRIVATE "LINKER:--no-as-needed")
target_compile_definitions(TestDistributed PRIVATE HVR_DATA_DIR="${HVR_DATA_DIR}")
target_include_directories(TestDistributed PRIVATE filters)
set(hvr_mpiexec ${MPIEXEC_EXECUTABLE} --oversubscribe)
execute_process(COMMAND id -u OUTPUT_VARIABLE hvr_uid OUTPUT_STRIP_TRAILING_WHITESPACE)
if (hvr_uid STREQUAL "0")
  list(APPEND hvr_mpiexec --allow-run-as-root)
endif ()
foreach (ranks 1 2 3 4)
  add_test(NAME TestDistributed.ranks${ranks}
    COMMAND ${hvr_mpiexec} ${MPIEXEC_NUMPROC_FLAG} ${ranks} $<TARGET_FILE:TestDistributed>)
  set_tests_properties(TestDistributed.ranks${ranks} PROPERTIES TIMEOUT 600)
endforeach ()

add_executable(UnitTestScaleModel examples/UnitTestScaleModel.cxx)
target_link_libraries(UnitTestScaleModel PRIVATE hvrScaleModel GTest::gtest_main)
gtest_discover_tests(UnitTestScaleModel DISCOVERY_TIMEOUT 60 TEST_PREFIX "UnitTestScaleModel.")

# The exact reference against closed forms, and the renderer against the reference.
add_executable(UnitTestReference examples/UnitTestReference.cxx)
target_link_libraries(UnitTestReference PRIVATE hvrReference GTest::gtest_main)
gtest_discover_tests(UnitTestReference DISCOVERY_TIMEOUT 60 TEST_PREFIX "UnitTestReference.")
find_program(HVR_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH)
foreach (scene fire cube options)
  if (scene STREQUAL "options")
    set(name Accuracy.ReferenceTakesTheRenderersSceneOptions)
  else ()
    set(name Accuracy.RendererConvergesToTheExactImage.${scene})
  endif ()
  add_test(NAME ${name}
    COMMAND ${HVR_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/examples/TestAccuracy.py
      --hvr-render $<TARGET_FILE:hvr-render> --hvr-reference $<TARGET_FILE:hvr-reference>
      --data-dir ${HVR_DATA_DIR} --scene ${scene}
      --workdir ${CMAKE_CURRENT_BINARY_DIR}/Accuracy.${scene})
  set_tests_properties(${name} PROPERTIES TIMEOUT 300)
endforeach ()
foreach (scene fire cube)
  set(name Accuracy.ExactModeMatchesTheExactImage.${scene})
  add_test(NAME ${name}
    COMMAND ${HVR_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/examples/TestAccuracy.py
      --hvr-render $<TARGET_FILE:hvr-render> --hvr-reference $<TARGET_FILE:hvr-reference>
      --data-dir ${HVR_DATA_DIR} --scene ${scene} --integration exact
      --workdir ${CMAKE_CURRENT_BINARY_DIR}/Accuracy.exact.${scene})
  set_tests_properties(${name} PROPERTIES TIMEOUT 300)
endforeach ()

# An error target instead of a sample count: the error it gives, against the exact image.
foreach (scene head fire cube)
  set(name ErrorTarget.MeasuredErrorMeetsTheTarget.${scene})
  add_test(NAME ${name}
    COMMAND ${HVR_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/examples/TestErrorTarget.py
      --hvr-render $<TARGET_FILE:hvr-render> --hvr-reference $<TARGET_FILE:hvr-reference>
      --data-dir ${HVR_DATA_DIR} --scene ${scene}
      --workdir ${CMAKE_CURRENT_BINARY_DIR}/ErrorTarget.${scene})
  set_tests_properties(${name} PROPERTIES TIMEOUT 300)
endforeach ()

# Agreement with VTK's exact integrator (vtkUnstructuredGridVolumeRayCastMapper with the linear
# ray integrator, ParaView's VTK in /usr/bin/python3, on an X server of its own).
find_program(HVR_XVFB_RUN xvfb-run REQUIRED)
foreach (scene fire cube)
  set(name VtkAgreement.ExactIntegratorMatchesHvr.${scene})
  add_test(NAME ${name}
    COMMAND ${HVR_XVFB_RUN} -a ${HVR_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/examples/TestVtkAgreement.py
      --hvr-render $<TARGET_FILE:hvr-render> --hvr-reference $<TARGET_FILE:hvr-reference>
      --data-dir ${HVR_DATA_DIR} --scene ${scene}
      --workdir ${CMAKE_CURRENT_BINARY_DIR}/VtkAgreement.${scene})
  set_tests_properties(${name} PROPERTIES TIMEOUT 300)
endforeach ()

# The study's quick mode, and its write-up against its own measurements.
add_test(NAME Study.QuickModeTablesHoldTheValuesItMeasured
  COMMAND ${HVR_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/scripts/TestStudy.py
    --build ${CMAKE_BINARY_DIR} --data-dir ${HVR_DATA_DIR}
    --script ${PROJECT_SOURCE_DIR}/scripts/study.py --workdir ${CMAKE_CURRENT_BINARY_DIR}/Study)
set_tests_properties(Study.QuickModeTablesHoldTheValuesItMeasured PROPERTIES TIMEOUT 600)

# What make bench-peers gives every renderer: the graded mesh, and hvr-tetrahedra's grids.
add_test(NAME BenchPeers.GradedMeshSpansSixDecadesAndTilesItsDomain
  COMMAND ${HVR_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/scripts/TestBenchPeersInputs.py
    --check graded-mesh --script ${PROJECT_SOURCE_DIR}/scripts/graded-mesh.py
    --workdir ${CMAKE_CURRENT_BINARY_DIR}/BenchPeers)
add_test(NAME BenchPeers.TetrahedraFileRendersAsItsInput
  COMMAND ${HVR_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/scripts/TestBenchPeersInputs.py
    --check tetrahedra --build ${CMAKE_BINARY_DIR} --data-dir ${HVR_DATA_DIR}
    --workdir ${CMAKE_CURRENT_BINARY_DIR}/BenchPeers)
set_tests_properties(BenchPeers.GradedMeshSpansSixDecadesAndTilesItsDomain
  BenchPeers.TetrahedraFileRendersAsItsInput PROPERTIES TIMEOUT 300)

add_executable(UnitTestPluginXml plugin/UnitTestPluginXml.cxx)
target_link_libraries(UnitTestPluginXml PRIVATE HVR::Filters VTK::IOXMLParser GTest::gtest_main)
target_compile_definitions(UnitTestPluginXml PRIVATE
  HVR_PLUGIN_XML="${PROJECT_SOURCE_DIR}/plugin/HVRFilters.xml")
gtest_discover_tests(UnitTestPluginXml DISCOVERY_TIMEOUT 60 TEST_PREFIX "UnitTestPluginXml.")

# ParaView-side tests: real pvbatch, pvserver, pvpython and paraview processes, driven by Python
# scripts under /usr/bin/python3 (which has numpy).
find_program(HVR_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH)
find_program(HVR_PVBATCH pvbatch REQUIRED)
find_program(HVR_PVPYTHON pvpython REQUIRED)
find_program(HVR_PVSERVER pvserver REQUIRED)
find_program(HVR_PARAVIEW paraview REQUIRED)
find_program(HVR_XVFB_RUN xvfb-run REQUIRED)
list(JOIN hvr_mpiexec " " hvr_mpiexec_string)
set(hvr_plugin_test_args
  --hvr-render $<TARGET_FILE:hvr-render>
  --plugin ${HVR_PLUGIN_PATH}
  --xmlfix $<TARGET_FILE:hvrXMLReparseFix>
  --data-dir ${HVR_DATA_DIR}
  --examples ${PROJECT_SOURCE_DIR}/examples
  --mpiexec "${hvr_mpiexec_string}")
function (hvr_plugin_test name script)
  add_test(NAME ${name}
    COMMAND ${HVR_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/plugin/${script} ${hvr_plugin_test_args}
      --workdir ${CMAKE_CURRENT_BINARY_DIR}/${name} ${ARGN})
  set_tests_properties(${name} PROPERTIES TIMEOUT 600)
endfunction ()
foreach (ranks 1 2)
  hvr_plugin_test(TestPvbatch.ranks${ranks} TestPvbatch.py --pvbatch ${HVR_PVBATCH} --ranks ${ranks})
endforeach ()
hvr_plugin_test(TestPvbatchOrbit TestPvbatchOrbit.py --pvbatch ${HVR_PVBATCH})
hvr_plugin_test(TestPvbatchPieces TestPvbatchPieces.py --pvbatch ${HVR_PVBATCH})
hvr_plugin_test(TestPvbatchDefaults TestPvbatchDefaults.py --pvbatch ${HVR_PVBATCH})
hvr_plugin_test(TestClientServer TestClientServer.py --pvserver ${HVR_PVSERVER}
  --pvpython ${HVR_PVPYTHON} --ranks 2)
# HVR Volume with opaque geometry on pvserver's 2 ranks equals builtin; both render under Xvfb.
hvr_plugin_test(TestClientServer.Representation TestClientServer.py --pvserver ${HVR_PVSERVER}
  --pvpython ${HVR_PVPYTHON} --ranks 2 --representation --xvfb-run ${HVR_XVFB_RUN})
hvr_plugin_test(TestGui TestGui.py --paraview ${HVR_PARAVIEW} --xvfb-run ${HVR_XVFB_RUN})
# HVR Volume in the GUI: one paraview run, then one test per identity on its screenshots.
hvr_plugin_test(RepresentationGui.Runs TestRepresentation.py --paraview ${HVR_PARAVIEW}
  --xvfb-run ${HVR_XVFB_RUN} --run-gui)
set_tests_properties(RepresentationGui.Runs PROPERTIES FIXTURES_SETUP hvr_representation_gui)
foreach (check IN ITEMS MatchesHvrRender:matches-hvr-render FollowsTheCamera:follows-camera
    ColorMapEditRerenders:color-map-edit ShadeMatchesHvrRender:shade ProgressClimbsToOne:progress
    DepthCompositingMatchesClosedForm:depth-compositing)
  string(REPLACE ":" ";" check "${check}")
  list(GET check 0 name)
  list(GET check 1 option)
  add_test(NAME RepresentationGui.${name}
    COMMAND ${HVR_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/plugin/TestRepresentation.py
      ${hvr_plugin_test_args} --workdir ${CMAKE_CURRENT_BINARY_DIR}/RepresentationGui.Runs
      --paraview ${HVR_PARAVIEW} --xvfb-run ${HVR_XVFB_RUN} --check ${option})
  set_tests_properties(RepresentationGui.${name} PROPERTIES TIMEOUT 120
    FIXTURES_REQUIRED hvr_representation_gui)
endforeach ()
if (HVR_ENABLE_CATALYST)
  hvr_plugin_test(TestCatalyst TestCatalyst.py --miniapp $<TARGET_FILE:hvr-miniapp>
    --miniapp-nocatalyst $<TARGET_FILE:hvr-miniapp-nocatalyst>)
endif ()

# Robustness (docs/reliability.md): every bad input, option, output and rank's failure ends in
# one clear error on every rank, no hang, nothing left behind; and thousands of random corrupt
# meshes, none of which may crash.
add_executable(UnitTestRobustness filters/UnitTestRobustness.cxx)
target_link_libraries(UnitTestRobustness PRIVATE HVR::Filters GTest::gtest_main)
target_include_directories(UnitTestRobustness PRIVATE filters)
gtest_discover_tests(UnitTestRobustness DISCOVERY_TIMEOUT 60 TEST_PREFIX "UnitTestRobustness.")
set(hvr_robustness_names
  inputs BadInputsEndInOneClearErrorWithNothingLeftBehind
  options OutOfRangeOptionsAreErrorsNotClamps
  outputs OutputsAreWrittenWholeOrNotAtAll
  ranks EveryRanksFailureEndsTheJobOnEveryRankWithOneMessage
  numeric FieldsFarFromZeroRenderAsTheFieldItself)
set(hvr_robustness_miniapp)
if (HVR_ENABLE_CATALYST)
  set(hvr_robustness_miniapp --hvr-miniapp $<TARGET_FILE:hvr-miniapp-nocatalyst>)
endif ()
while (hvr_robustness_names)
  list(POP_FRONT hvr_robustness_names group name)
  add_test(NAME Robustness.${name}
    COMMAND ${HVR_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/robustness/TestRobustness.py
      --hvr-render $<TARGET_FILE:hvr-render> ${hvr_robustness_miniapp}
      --mpiexec "${hvr_mpiexec_string}" --group ${group}
      --workdir ${CMAKE_CURRENT_BINARY_DIR}/Robustness.${group}
      --results ${CMAKE_BINARY_DIR}/reliability)
  set_tests_properties(Robustness.${name} PROPERTIES TIMEOUT 600)
endwhile ()

# Every Python snippet of the user guide, run as written.
add_test(NAME UserGuide.EveryPythonSnippetRunsAsWritten
  COMMAND ${HVR_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/docs/TestUserGuideSnippets.py
    --guide ${PROJECT_SOURCE_DIR}/docs/user-guide.md --build ${CMAKE_BINARY_DIR}
    --data-dir ${HVR_DATA_DIR} --pvpython ${HVR_PVPYTHON} --xvfb-run ${HVR_XVFB_RUN}
    --workdir ${CMAKE_CURRENT_BINARY_DIR}/UserGuide)
set_tests_properties(UserGuide.EveryPythonSnippetRunsAsWritten PROPERTIES TIMEOUT 300)

# Every time limit above times HVR_TEST_TIMEOUT_SCALE: the sanitizer build (make test-sanitize)
# runs several times slower than Release, and its tests must not be cut off for that.
set(HVR_TEST_TIMEOUT_SCALE 1 CACHE STRING
  "Factor on every test's time limit (make test-sanitize raises it for the slower build)")
if (NOT HVR_TEST_TIMEOUT_SCALE EQUAL 1)
  get_property(hvr_tests DIRECTORY PROPERTY TESTS)
  foreach (test IN LISTS hvr_tests)
    get_test_property(${test} TIMEOUT limit)
    if (limit)
      math(EXPR limit "${limit} * ${HVR_TEST_TIMEOUT_SCALE}")
      set_tests_properties(${test} PROPERTIES TIMEOUT ${limit})
    endif ()
  endforeach ()
endif ()
