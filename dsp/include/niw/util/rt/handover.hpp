// Handing a heavy object (e.g. a loaded footprint library) from a worker thread to the
// audio thread and back for freeing: the worker publishes, the audio thread adopts the
// newest at a block boundary and retires the one it replaces onto a retire list that the
// worker empties. Two single-producer single-consumer queues (spsc.hpp), so the audio
// side never blocks, allocates or frees, and every object is freed exactly once however
// fast publications arrive (one published while the audio thread has not yet taken the
// last is kept pending; a newer one frees it, unseen).
#pragma once

#include <atomic>
#include <cstddef>
#include <memory>

#include "niw/util/rt/spsc.hpp"

namespace niw::rt {

template <class T, std::size_t N = 8>
class Handover {
public:
    Handover() = default;
    Handover(const Handover&) = delete;
    Handover& operator=(const Handover&) = delete;
    // Once both threads have stopped using it.
    ~Handover()
    {
        T* p = nullptr;
        while (incoming_.pop(p)) delete p;
        while (retired_.pop(p)) delete p;
        delete pending_;
        delete current_.load(std::memory_order_relaxed);
    }

    // --- worker side (one thread)
    // Offers a new object; an earlier one the audio side has not taken is freed.
    void publish(std::unique_ptr<T> p)
    {
        delete pending_;
        pending_ = p.release();
        collect();
    }
    // Frees what the audio side retired and sends a pending object. Call it regularly.
    // Returns how many objects it freed.
    std::size_t collect()
    {
        std::size_t freed = 0;
        T* p = nullptr;
        while (retired_.pop(p)) delete p, ++freed;
        if (pending_ && incoming_.push(pending_)) pending_ = nullptr;
        return freed;
    }
    // The object the audio side uses now (it stays valid on the worker until that thread's
    // next collect(), since only collect() frees).
    T* active() const noexcept { return current_.load(std::memory_order_acquire); }

    // --- audio side (one thread; no allocation, no lock, no free)
    // Adopts the newest published object (retiring the replaced ones) and returns it.
    // Returns whether it changed through `changed`.
    T* take(bool* changed = nullptr) noexcept
    {
        T* cur = current_.load(std::memory_order_relaxed);
        T* n = nullptr;
        bool swapped = false;
        // Only take one if the one it replaces can be retired (else next block).
        while (!retired_.full() && incoming_.pop(n)) {
            if (cur) retired_.push(cur);
            cur = n;
            swapped = true;
        }
        if (swapped) current_.store(cur, std::memory_order_release);
        if (changed) *changed = swapped;
        return cur;
    }

private:
    SpscQueue<T*, N> incoming_;  // worker -> audio
    SpscQueue<T*, N> retired_;   // audio -> worker
    T* pending_ = nullptr;       // worker's
    std::atomic<T*> current_{nullptr};
};

}  // namespace niw::rt
