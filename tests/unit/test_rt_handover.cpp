// The real-time hand-over (dsp/include/niw/util/rt/spsc.hpp, handover.hpp): the queue is
// FIFO and bounded; two threads pass every value once, in order; objects published
// faster than the audio side takes them are each freed exactly once (the leak checker of
// the sanitizer build would also see a lost one); the audio side allocates nothing.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdint>
#include <memory>
#include <thread>

#include "alloc_count.hpp"
#include "niw/util/rt/handover.hpp"
#include "niw/util/rt/spsc.hpp"

namespace {

struct Counted {
    std::atomic<int>* alive;
    int id;
    Counted(std::atomic<int>* a, int i) : alive(a), id(i) { alive->fetch_add(1); }
    ~Counted() { alive->fetch_sub(1); }
};

}  // namespace

TEST(RtSpsc, BoundedAndFirstInFirstOut)
{
    niw::rt::SpscQueue<int, 4> q;
    int v = 0;
    EXPECT_TRUE(q.empty());
    EXPECT_FALSE(q.pop(v));
    EXPECT_TRUE(q.push(1));
    EXPECT_TRUE(q.push(2));
    EXPECT_TRUE(q.push(3));
    EXPECT_TRUE(q.full());
    EXPECT_FALSE(q.push(4));  // N slots hold N - 1
    ASSERT_TRUE(q.pop(v));
    EXPECT_EQ(v, 1);
    EXPECT_TRUE(q.push(4));
    for (int want : {2, 3, 4}) {
        ASSERT_TRUE(q.pop(v));
        EXPECT_EQ(v, want);
    }
    EXPECT_TRUE(q.empty());
}

TEST(RtSpsc, TwoThreadsPassEveryValueOnceInOrder)
{
    niw::rt::SpscQueue<std::uint32_t, 16> q;
    constexpr std::uint32_t n = 50000;
    std::thread producer([&] {
        for (std::uint32_t i = 1; i <= n;)
            if (q.push(i)) ++i;
            else std::this_thread::yield();
    });
    std::uint32_t want = 1, v = 0;
    while (want <= n) {
        if (q.pop(v)) {
            ASSERT_EQ(v, want);
            ++want;
        } else {
            std::this_thread::yield();
        }
    }
    producer.join();
    EXPECT_TRUE(q.empty());
}

TEST(RtHandover, PublishingFasterThanTakingFreesEveryObjectOnce)
{
    // The worker publishes 2000 objects while the "audio" thread takes whatever is newest;
    // some are superseded before they are seen, some are retired after use. None may be
    // lost or freed twice, and the taken ids only grow.
    std::atomic<int> alive{0};
    {
        niw::rt::Handover<Counted, 4> h;
        std::atomic<bool> done{false};
        std::thread audio([&] {
            int last = -1;
            while (!done.load()) {
                if (Counted* c = h.take()) {
                    EXPECT_GE(c->id, last);
                    last = c->id;
                }
            }
        });
        for (int i = 0; i < 2000; ++i) {
            h.publish(std::make_unique<Counted>(&alive, i));
            if (i % 3 == 0) std::this_thread::yield();
        }
        // Until the audio side has taken the last (bounded: a stuck hand-over fails below).
        for (int k = 0; k < 2000000 && !(h.active() && h.active()->id == 1999); ++k) {
            h.collect();
            std::this_thread::yield();
        }
        done.store(true);
        audio.join();
        h.collect();
        EXPECT_LE(alive.load(), 6);  // the current one, the pending one and those in the two queues at most
        ASSERT_NE(h.active(), nullptr);
        EXPECT_EQ(h.active()->id, 1999);
    }
    EXPECT_EQ(alive.load(), 0);
}

TEST(RtHandover, TheAudioSideAllocatesNothingAndRetiresTheReplaced)
{
    std::atomic<int> alive{0};
    niw::rt::Handover<Counted, 4> h;
    EXPECT_EQ(h.take(), nullptr);
    h.publish(std::make_unique<Counted>(&alive, 1));
    bool changed = false;
    {
        niw::test::AllocationCounter count;
        Counted* a = h.take(&changed);
        ASSERT_NE(a, nullptr);
        EXPECT_EQ(a->id, 1);
        EXPECT_TRUE(changed);
        EXPECT_EQ(h.take(&changed), a);
        EXPECT_FALSE(changed);
        EXPECT_EQ(count.allocations(), 0u);
    }
    h.publish(std::make_unique<Counted>(&alive, 2));
    h.publish(std::make_unique<Counted>(&alive, 3));  // 2 was already sent: both queued
    EXPECT_EQ(alive.load(), 3);
    {
        niw::test::AllocationCounter count;
        EXPECT_EQ(h.take()->id, 3);
        EXPECT_EQ(count.allocations(), 0u);
    }
    EXPECT_EQ(alive.load(), 3);      // the audio side frees nothing itself
    EXPECT_EQ(h.collect(), 2u);      // 1 and 2, retired
    EXPECT_EQ(alive.load(), 1);
    // Never taken (the audio side stopped): a newer publication frees the pending one.
    for (int i = 10; i < 30; ++i) h.publish(std::make_unique<Counted>(&alive, i));
    EXPECT_LE(alive.load(), 1 + 3 + 1);
}
