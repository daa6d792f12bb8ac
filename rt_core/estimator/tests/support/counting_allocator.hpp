#pragma once
// Counts heap allocations of the whole test binary: operator new (every form) and, outside
// sanitizer builds (which own malloc), malloc, calloc, realloc and aligned allocations.
#include <cstdint>

namespace legato::test {

struct AllocationCounts {
  std::uint64_t operator_new = 0;
  std::uint64_t malloc_family = 0;
  [[nodiscard]] std::uint64_t total() const { return operator_new + malloc_family; }
};

AllocationCounts allocation_counts();
/// True when malloc itself is counted (false under ASan, which replaces it).
bool counts_malloc();

}  // namespace legato::test
