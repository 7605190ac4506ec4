#include "io/workers.hpp"

#include <algorithm>
#include <atomic>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace chromatag::io {

std::size_t worker_count(int threads, std::size_t items) {
    const std::size_t cores = std::max(1u, std::thread::hardware_concurrency());
    return std::min<std::size_t>(threads > 0 ? static_cast<std::size_t>(threads) : cores, items);
}

int threads_each(int threads, std::size_t items) { return worker_count(threads, items) > 1 ? 1 : threads; }

void on_workers(std::size_t count, int threads, const std::function<Work()>& make_worker) {
    std::atomic<std::size_t> next{0};
    std::mutex mutex;
    std::exception_ptr failure;
    const auto run = [&] {
        try {
            const Work work = make_worker();
            for (std::size_t i; (i = next++) < count;) work(i);
        } catch (...) {
            std::lock_guard lock(mutex);
            if (!failure) failure = std::current_exception();
            next = count;  // the others stop after their current item
        }
    };
    std::vector<std::thread> others;
    for (std::size_t t = 1; t < worker_count(threads, count); ++t) others.emplace_back(run);
    run();
    for (std::thread& t : others) t.join();
    if (failure) std::rethrow_exception(failure);
}

}  // namespace chromatag::io
