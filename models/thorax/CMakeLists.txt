# costa_models_thorax: ribs (Holcombe 2016 paths, Belytschko–Schwer beams), costal cartilage,
# sternum and the thoracic-wall tissue of the hybrid body; the Kindig 2009 isolated-rib test.
add_library(costa_models_thorax STATIC
  rib_geometry.cpp
  kindig_rib_test.cpp
  thoracic_wall.cpp
  hex_smooth.cpp)  # the hex quality smoother (hex_smooth.h): the wall's and models/organs' lungs'
target_link_libraries(costa_models_thorax PUBLIC costa_deformable costa_analysis costa_core
  costa_models_skeleton
  PRIVATE costa_warnings)
target_include_directories(costa_models_thorax PUBLIC ${CMAKE_SOURCE_DIR})
target_compile_definitions(costa_models_thorax PRIVATE
  COSTA_THORAX_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")

# Developer tool: one rib's Kindig test to CSV (build/bin/kindig_rib).
add_executable(kindig_rib kindig_main.cpp)
target_link_libraries(kindig_rib PRIVATE costa_models_thorax costa_warnings)

# Developer tool: the thorax at t = 0 as VTU (build/bin/thorax_vtu; README picture).
add_executable(thorax_vtu thorax_vtu.cpp)
target_link_libraries(thorax_vtu PRIVATE costa_models_thorax costa_deformable_io costa_warnings)
