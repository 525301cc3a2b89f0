# SPDX-FileCopyrightText: HVR developers
# SPDX-License-Identifier: BSD-3-Clause
add_executable(UnitTestWorklets worklets/UnitTestRenderer.cxx)
target_link_libraries(UnitTestWorklets PRIVATE hvrWorklets GTest::gtest_main)
gtest_discover_tests(UnitTestWorklets DISCOVERY_TIMEOUT 60)

add_executable(UnitTestFilter filters/UnitTestFilter.cxx)
target_link_libraries(UnitTestFilter PRIVATE hvrXMLReparseFix hvrInput GTest::gtest_main)
target_link_options(UnitTestFilter PRIVATE "LINKER:--no-as-needed")
target_compile_definitions(UnitTestFilter PRIVATE HVR_DATA_DIR="${HVR_DATA_DIR}")
target_include_directories(UnitTestFilter PRIVATE filters)
gtest_discover_tests(UnitTestFilter DISCOVERY_TIMEOUT 60)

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
