# costa_models_organs: heart (Guccione), lungs (Fung/Vawter lung), aorta and superior vena cava
# (shell walls filled with a blood-like solid), diaphragm, generated inside the cage envelope of
# the skeletal landmarks (models/skeleton/anatomy.h) or fitted inside models/thorax's inner wall
# (OrganOptions::wall); the cavity layouts "thesis" and "filled".
add_library(costa_models_organs STATIC
  organs.cpp
  inner_wall.cpp)
# costa_models_tissue: the muscle card of OrganOptions::heart_myocardium = "muscle".
target_link_libraries(costa_models_organs PUBLIC costa_deformable costa_core costa_models_thorax costa_models_tissue Eigen3::Eigen
  PRIVATE costa_warnings)
target_include_directories(costa_models_organs PUBLIC ${CMAKE_SOURCE_DIR})
