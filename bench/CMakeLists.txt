# bench: costa-bench, the Google Benchmark executable (build/bin/costa-bench; not a timed test).
find_package(benchmark REQUIRED)

# deformable (issue 3): element kernels (element-cycles/s as items_per_second) and whole step;
# couplings (issue 4): the coupled step of the GEBOD skeleton with a tied FE block;
# the coarse hybrid body's step (issue #6 (c)); the penalty tied contact with/without its stability cap;
# the closest-point projection on a master face (projectOnSegment, flat and twisted; the old 8-step Newton).
add_executable(costa-bench bench_deformable.cpp bench_coupled_step.cpp bench_body_step.cpp bench_tied_contact.cpp
  bench_projection.cpp)
target_link_libraries(costa-bench PRIVATE costa_deformable costa_couplings costa_models costa_models_tissue
  costa_models_body benchmark::benchmark_main costa_warnings)
