# costa_case_harness: what every case executable shares: the common command line and settings,
# data tables, the summary.json pieces (run_summary.h), the skeleton-driven rigid contact stage.
add_library(costa_case_harness STATIC
  options.cpp
  run_summary.cpp
  table.cpp
  skeleton_contact.cpp
  vtk_frames.cpp
  rigid_loop.cpp
  hybrid_case.cpp
  body_keys.cpp
  contact_curves.cpp
  node_trace.cpp
  sensors.cpp)
target_link_libraries(costa_case_harness
  PUBLIC costa_models costa_models_body costa_rigid costa_rigid_contact costa_analysis costa_core CLI11::CLI11
  PRIVATE costa_warnings)
target_include_directories(costa_case_harness PUBLIC ${CMAKE_SOURCE_DIR})
