// A minimal fork-join loop over index blocks; deterministic block boundaries.
#pragma once
#include <algorithm>
#include <atomic>
#include <cstddef>
#include <exception>
#include <thread>
#include <vector>

namespace bvx::detail {

inline unsigned resolveThreads(unsigned requested) {
    unsigned hw = std::max(1u, std::thread::hardware_concurrency());
    return requested == 0 ? hw : requested;
}

// Splits [0, count) into `blocks` contiguous ranges and runs fn(begin, end, block) for each,
// on up to `threads` threads. Block b always covers the same range, whatever the thread count;
// which thread runs it is not fixed (fn must not depend on that).
template <typename Fn>
void parallelBlocks(std::size_t count, std::size_t blocks, unsigned threads, Fn&& fn) {
    blocks = std::max<std::size_t>(1, blocks);
    auto range = [&](std::size_t b) { return std::pair{count * b / blocks, count * (b + 1) / blocks}; };
    if (threads <= 1 || blocks == 1 || count < 2) {
        for (std::size_t b = 0; b < blocks; ++b) {
            auto [lo, hi] = range(b);
            fn(lo, hi, b);
        }
        return;
    }
    const unsigned n = unsigned(std::min<std::size_t>(threads, blocks));
    // Blocks are taken in order by whichever thread is free (a descheduled thread does not hold
    // back the others); each block's range, and so the result, is fixed.
    std::atomic<std::size_t> next{0};
    auto work = [&](unsigned) {
        for (std::size_t b; (b = next.fetch_add(1, std::memory_order_relaxed)) < blocks;) {
            auto [lo, hi] = range(b);
            fn(lo, hi, b);
        }
    };
    // n - 1 new threads; the caller works too instead of waiting. An exception (bad_alloc) in any
    // thread is rethrown here once all have stopped, not left to terminate the process.
    std::vector<std::exception_ptr> failed(n);
    auto guarded = [&](unsigned t) {
        try {
            work(t);
        } catch (...) {
            failed[t] = std::current_exception();
        }
    };
    std::vector<std::thread> pool;
    unsigned started = 1;
    try {  // a thread that cannot be created: the others take its blocks
        pool.reserve(n - 1);
        for (; started < n; ++started) pool.emplace_back(guarded, started);
    } catch (...) {
    }
    guarded(0);
    for (auto& th : pool) th.join();
    for (const auto& e : failed)
        if (e) std::rethrow_exception(e);
}

}  // namespace bvx::detail
