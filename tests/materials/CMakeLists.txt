costa_add_test(costa_materials_tests
  SOURCES test_registry.cpp test_consistency.cpp test_elastic_failure.cpp test_plasticity.cpp
          test_viscoelastic.cpp test_rubber.cpp test_hyperelastic.cpp test_no_allocation.cpp
  LIBS costa_materials costa_test_allocation_counter)  # test_no_allocation.cpp counts operator new
