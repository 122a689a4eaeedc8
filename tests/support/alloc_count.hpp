// Counts heap allocations made by this thread, so a test can assert that a perform
// routine or a per-frame path allocates nothing:
//
//   niw::test::AllocationCounter count;
//   decoder.push(bytes, ...);
//   EXPECT_EQ(count.allocations(), 0u);
//
// Plain builds interpose malloc/calloc/realloc/aligned allocation (operator new goes
// through malloc); sanitizer builds use the sanitizer's own malloc hooks.
#pragma once

#include <cstddef>
#include <cstdint>

namespace niw::test {

// Allocations by the calling thread since the program started.
uint64_t thread_allocations();

class AllocationCounter {
public:
    AllocationCounter() : start_(thread_allocations()) {}
    uint64_t allocations() const { return thread_allocations() - start_; }

private:
    uint64_t start_;
};

}  // namespace niw::test
