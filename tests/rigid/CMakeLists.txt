# Rigid layer tests: the GEBOD skeleton (models/gebod) on Simbody. test_ndebug_layout.cpp
# includes Simbody, so the executable links costa_simbody (-UNDEBUG).
costa_add_test(test_rigid
  SOURCES test_skeleton_model.cpp test_joint_laws.cpp test_dynamics.cpp test_urdf_errors.cpp
          test_postures.cpp test_ndebug_layout.cpp
  LIBS costa_models costa_rigid costa_simbody)
costa_add_test(test_rigid_free_bodies SOURCES test_free_bodies.cpp LIBS costa_models costa_rigid)  # pendulum (F)
# GCC's -Warray-bounds fires inside SimTK's small-matrix headers (Row.h) when they are inlined
# into this unit under the ASan build: a false positive in third-party code, silenced here only.
set_source_files_properties(test_ndebug_layout.cpp PROPERTIES COMPILE_OPTIONS -Wno-array-bounds)

# The committed URDF is what models/gebod/make_urdf.py generates from the GEBOD dimensions.
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  add_test(NAME rigid.GebodUrdfIsGenerated
    COMMAND sh -c "${Python3_EXECUTABLE} ${CMAKE_SOURCE_DIR}/models/gebod/make_urdf.py | diff - ${CMAKE_SOURCE_DIR}/models/gebod/gebod_m50.urdf")
endif()
# Counts allocations with the replaced global operator new of tests/common/allocation_counter.h.
costa_add_test(test_rigid_no_allocation SOURCES test_no_allocation.cpp
  LIBS costa_models costa_rigid costa_test_allocation_counter)
