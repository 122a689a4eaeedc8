// Counts heap allocations made by this thread, so a test can assert that a perform
// routine or a per-frame path allocates nothing:
//
//   niw::test::AllocationCounter count;
//   decoder.push(bytes, ...);
//   EXPECT_EQ(count.allocations(), 0u);
//
// Plain builds interpose malloc/calloc/realloc/aligned allocation (operator new goes
// through malloc); sanitizer builds use the sanitizer's own malloc hooks.
//
// Pd-level tests use the same file as a preloaded library (build/tests/
// libniw_alloccount.so, LD_PRELOAD into the real pd); the test external [alloccount]
// reads the count through the C entry point below.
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

// The same count with C linkage, so that a plain-C Pd external can find it with
// dlsym(RTLD_DEFAULT, "niw_test_thread_allocations") when this file is preloaded.
extern "C" uint64_t niw_test_thread_allocations(void);
