// costa/tests/common/allocation_counter.h — counts the calls of the global operator new, for the
// hot-loop rule "no allocation per element or per step" (tests/materials/test_no_allocation.cpp,
// tests/rigid/test_no_allocation.cpp). allocation_counter.cpp replaces the global operator
// new/delete of the test executable that links the CMake target costa_test_allocation_counter
// (tests/CMakeLists.txt) by malloc/free plus a counter that counts only while an
// AllocationCounter is counting. Test code only; one counter counting at a time.
#pragma once

namespace costa::test_support {

/// Counts global operator new calls (any thread) from construction until stop().
class AllocationCounter {
public:
  AllocationCounter();   ///< resets the count and starts counting
  ~AllocationCounter();  ///< stops counting (if stop() was not called)
  AllocationCounter(const AllocationCounter&) = delete;
  AllocationCounter& operator=(const AllocationCounter&) = delete;
  /// Stops counting; the number of operator new calls counted.
  long stop();
};

}  // namespace costa::test_support
