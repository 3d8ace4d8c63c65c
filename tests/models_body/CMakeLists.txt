# Hybrid body assembly: mass bookkeeping, positioning, mesh quality, VTU, quiet gravity runs,
# and the harness's --rigid/--deformable resolution for the hybrid segment names.
# Tests whose suite name ends in "Long" carry the ctest label `long` (the 20 ms quiet runs of
# the whole body; CI runs the 2 ms versions).
add_executable(costa_models_body_tests
  test_body_assembly.cpp test_body_shoulder.cpp test_mesh_quality.cpp test_segment_options.cpp
  test_body_organ_contact.cpp test_body_shoulder_contact.cpp test_body_cage_spine_contact.cpp)
target_link_libraries(costa_models_body_tests PRIVATE costa_models_body costa_models_shoulder costa_case_harness
  GTest::gtest_main costa_warnings)
target_compile_definitions(costa_models_body_tests PRIVATE
  COSTA_SOURCE_DIR="${CMAKE_SOURCE_DIR}" COSTA_BINARY_DIR="${CMAKE_BINARY_DIR}")
gtest_discover_tests(costa_models_body_tests DISCOVERY_TIMEOUT 60
  TEST_FILTER "-*Long.*"
  PROPERTIES TIMEOUT 600 ENVIRONMENT OMP_NUM_THREADS=1 ENVIRONMENT_MODIFICATION OMP_WAIT_POLICY=set:PASSIVE)
gtest_discover_tests(costa_models_body_tests DISCOVERY_TIMEOUT 60
  TEST_FILTER "*Long.*" TEST_SUFFIX ".long"
  PROPERTIES TIMEOUT 1800 LABELS long ENVIRONMENT OMP_NUM_THREADS=1 ENVIRONMENT_MODIFICATION OMP_WAIT_POLICY=set:PASSIVE)
# `costa describe --body` run as a process: the stable steps it reports (JSON).
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND AND TARGET costa)
  add_test(NAME costa_describe_body_cli
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_describe_body_cli.py
            $<TARGET_FILE:costa> ${CMAKE_CURRENT_BINARY_DIR}/describe_body_cli)
endif()
