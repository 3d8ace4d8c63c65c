# costa_models_body: the hybrid body (README "Hybrid body model"): per-segment rigid/deformable
# choice, assembly of the skeleton URDF (models/skeleton), thorax (models/thorax), tissue
# segments (models/tissue) and organs (models/organs) into one skeleton + one FE mesh with
# their couplings; mass bookkeeping, positioning, mesh quality, VTU output.
add_library(costa_models_body STATIC
  hybrid_body.cpp
  body_sources.cpp
  cage_spine_contact.cpp
  mesh_quality.cpp
  body_vtk.cpp
  quiet_run.cpp)
target_link_libraries(costa_models_body
  PUBLIC costa_models costa_models_skeleton costa_models_tissue costa_models_thorax costa_models_organs costa_models_shoulder costa_couplings costa_deformable costa_rigid costa_core
  PRIVATE tinyxml2::tinyxml2 costa_warnings)
target_include_directories(costa_models_body PUBLIC ${CMAKE_SOURCE_DIR})

# costa-quiet-run: the quiet-run diagnostic (quiet_run.h): free fall of the body, per-part
# relative motion, Jacobians, glue and tie forces; switches that remove one group at a time.
add_executable(costa-quiet-run quiet_run_main.cpp)
target_link_libraries(costa-quiet-run PRIVATE costa_models_body costa_warnings)
