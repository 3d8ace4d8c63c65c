costa_add_test(costa_structural_tests
  SOURCES test_beam_kernel.cpp test_beam.cpp test_discrete.cpp test_shell.cpp
    test_scaling_blowup.cpp test_discrete_mass_scaling.cpp test_point_moduli.cpp
    test_crack_closure.cpp
  LIBS costa_deformable)
