#include <gtest/gtest.h>

#include <memory>
#include <vector>

#include "alloc_count.hpp"

TEST(AllocationCounter, SeesNewAndVector)
{
    niw::test::AllocationCounter count;
    auto p = std::make_unique<int>(3);
    std::vector<double> v(100);
    EXPECT_GE(count.allocations(), 2u);
}

TEST(AllocationCounter, ZeroForArithmetic)
{
    int x[16] = {};
    niw::test::AllocationCounter count;
    for (int i = 0; i < 16; ++i) x[i] = i * i;
    EXPECT_EQ(count.allocations(), 0u);
    EXPECT_EQ(x[15], 225);
}
