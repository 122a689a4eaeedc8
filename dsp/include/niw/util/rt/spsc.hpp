// A bounded single-producer single-consumer queue for handing values between a worker
// thread and the audio thread without locks or allocation (the real-time rules of the
// Pd objects: nothing in perform may block or allocate). Plain C++, no Pd.
#pragma once

#include <array>
#include <atomic>
#include <cstddef>
#include <type_traits>

namespace niw::rt {

// N slots hold N - 1 values. push() belongs to one thread, pop() to one other.
template <class T, std::size_t N>
class SpscQueue {
    static_assert(N >= 2, "a queue of one slot holds nothing");
    static_assert(std::is_trivially_copyable_v<T>, "values are copied in and out without locks");

public:
    // Producer: false (and v not taken) when full.
    bool push(const T& v) noexcept
    {
        const std::size_t h = head_.load(std::memory_order_relaxed), next = (h + 1) % N;
        if (next == tail_.load(std::memory_order_acquire)) return false;
        slots_[h] = v;
        head_.store(next, std::memory_order_release);
        return true;
    }
    // Producer: whether push() would fail now (the consumer can only make room).
    bool full() const noexcept { return (head_.load(std::memory_order_relaxed) + 1) % N == tail_.load(std::memory_order_acquire); }
    // Consumer: false when empty.
    bool pop(T& v) noexcept
    {
        const std::size_t t = tail_.load(std::memory_order_relaxed);
        if (t == head_.load(std::memory_order_acquire)) return false;
        v = slots_[t];
        tail_.store((t + 1) % N, std::memory_order_release);
        return true;
    }
    // Either side: a snapshot.
    bool empty() const noexcept { return head_.load(std::memory_order_acquire) == tail_.load(std::memory_order_acquire); }

private:
    // No cache-line alignment: objects holding a queue are made by allocators (Pd's) that
    // align to max_align_t only.
    std::array<T, N> slots_{};
    std::atomic<std::size_t> head_{0};
    std::atomic<std::size_t> tail_{0};
};

}  // namespace niw::rt
