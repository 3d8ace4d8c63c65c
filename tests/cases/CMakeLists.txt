# Case tests: the sled executable's command-line contract, its impulse/momentum balance, and a
# regression of its peak plate forces against stored reference summaries (tests/cases/reference);
# the sled on the hybrid body (a few ms with a deformable pelvis, coarse); the hybrid body keys
# (cases/harness/hybrid_case.h) of the pendulum, sled and ballistic specs.
if(TARGET sled)
  costa_add_test(test_cases
    SOURCES test_sled.cpp test_sled_hybrid.cpp test_harness.cpp test_hybrid_case.cpp test_hybrid_keys.cpp test_chest_band_axis.cpp
    LIBS costa_case_harness costa_case_sled costa_case_pendulum costa_case_ballistic costa_core)
  add_dependencies(test_cases sled)
endif()
