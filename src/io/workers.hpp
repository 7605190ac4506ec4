#pragma once
// Items 0..count-1 shared out to threads, for pages and files. Each thread
// asks `make_worker` once for a callable (so it can own, say, a detector)
// and takes items in turn. The first exception stops the others and is
// rethrown here.
#include <algorithm>
#include <atomic>
#include <cstddef>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace chromatag::io {

inline std::size_t worker_count(int threads, std::size_t items) {
    const std::size_t cores = std::max(1u, std::thread::hardware_concurrency());
    return std::min<std::size_t>(threads > 0 ? static_cast<std::size_t>(threads) : cores, items);
}

template <typename MakeWorker>
void on_workers(std::size_t count, int threads, const MakeWorker& make_worker) {
    std::atomic<std::size_t> next{0};
    std::mutex mutex;
    std::exception_ptr failure;
    const auto run = [&] {
        try {
            auto work = make_worker();
            for (std::size_t i; (i = next++) < count;) work(i);
        } catch (...) {
            std::lock_guard lock(mutex);
            if (!failure) failure = std::current_exception();
            next = count;  // the others stop after their current item
        }
    };
    std::vector<std::thread> threads_;
    for (std::size_t t = 1; t < worker_count(threads, count); ++t) threads_.emplace_back(run);
    run();
    for (std::thread& t : threads_) t.join();
    if (failure) std::rethrow_exception(failure);
}

}  // namespace chromatag::io
