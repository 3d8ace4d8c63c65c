# One test executable per layer, registered with CTest through gtest_discover_tests.
find_package(GTest REQUIRED)
include(GoogleTest)

# costa_add_test(NAME SOURCES... LIBS ...) -> an executable tests/bin/NAME with GTest::gtest_main.
function(costa_add_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest_main costa_warnings)
  target_compile_definitions(${name} PRIVATE
    COSTA_SOURCE_DIR="${CMAKE_SOURCE_DIR}" COSTA_BINARY_DIR="${CMAKE_BINARY_DIR}")
  # One OpenMP thread by default and no spinning at barriers: ctest -j2 on 2 cores already
  # fills the machine, and a solver thread spinning on a barrier while its partner is
  # descheduled made a 2-thread body step ~40x slower on a loaded machine (issue #6 speed work).
  # Tests that ask for threads (SolverOptions::threads, --threads) still get them.
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600
    ENVIRONMENT "OMP_NUM_THREADS=1" ENVIRONMENT_MODIFICATION "OMP_WAIT_POLICY=set:PASSIVE")
endfunction()

# The counting global operator new/delete of the no-allocation tests (common/allocation_counter.h),
# an object library so that its objects (the replacement functions) always join the executable.
# GCC 12 flags the free() in the replacement operator delete as mismatched: a false positive for a
# replacement function, silenced here only.
add_library(costa_test_allocation_counter OBJECT common/allocation_counter.cpp)
target_link_libraries(costa_test_allocation_counter PRIVATE costa_warnings)
target_compile_options(costa_test_allocation_counter PRIVATE -Wno-mismatched-new-delete)

# Every layer's tests; a missing folder is a configure error, not a silently skipped layer.
foreach(layer core analysis materials deformable deformable_io structural rigid contact couplings
              models_skeleton models_thorax models_tissue models_organs models_shoulder models_body cases
              pendulum sensors
              studies ballistic)
  add_subdirectory(${layer})
endforeach()

# The READMEs' relative links, gtest citations (`Suite.Name`) and repository paths resolve
# (scripts/check_docs.py, python3 standard library only; no build target needed).
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  add_test(NAME docs_links_and_test_names
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_SOURCE_DIR}/scripts/check_docs.py ${CMAKE_SOURCE_DIR})
  # The checker itself: planted broken links, anchors, citations and paths must be reported.
  add_test(NAME docs_checker_self_test
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_SOURCE_DIR}/scripts/check_docs.py --self-test)
  set_tests_properties(docs_links_and_test_names docs_checker_self_test PROPERTIES LABELS docs TIMEOUT 60)
else()
  message(WARNING "tests: no python3: the README link check (scripts/check_docs.py) is not registered")
endif()
