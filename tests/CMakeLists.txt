# SPDX-FileCopyrightText: HVR developers
# SPDX-License-Identifier: BSD-3-Clause
add_executable(UnitTestWorklets worklets/UnitTestRenderer.cxx)
target_link_libraries(UnitTestWorklets PRIVATE hvrWorklets GTest::gtest_main)
gtest_discover_tests(UnitTestWorklets DISCOVERY_TIMEOUT 60)
