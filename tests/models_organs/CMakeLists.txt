# mesh_quality.cpp (models/body, read only) is compiled in for the organs' quality report: the
# organs do not link the whole body library.
costa_add_test(costa_models_organs_tests
  SOURCES test_organs.cpp test_organs_wall.cpp test_organs_stability.cpp organs_stability.cpp
          test_organs_layers.cpp test_organs_impact_cards.cpp test_organs_quality.cpp
          ${CMAKE_SOURCE_DIR}/models/body/mesh_quality.cpp
  LIBS costa_models_organs costa_models_skeleton costa_models_thorax)
# The heart-element comparison (four 20 ms runs): ctest label `long`, outside CI.
add_executable(costa_models_organs_long_tests
  test_organs_heart_element.cpp organs_stability.cpp ${CMAKE_SOURCE_DIR}/models/body/mesh_quality.cpp)
target_link_libraries(costa_models_organs_long_tests PRIVATE costa_models_organs costa_models_skeleton
  costa_models_thorax GTest::gtest_main costa_warnings)
gtest_discover_tests(costa_models_organs_long_tests DISCOVERY_TIMEOUT 60 TEST_SUFFIX ".long"
  PROPERTIES TIMEOUT 1200 LABELS long)
