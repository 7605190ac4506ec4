// Cancelling a run, and what SIGINT, SIGTERM, SIGHUP (the terminal gone)
// and SIGQUIT do to the programs.
#include <pthread.h>
#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <iterator>
#include <mutex>
#include <set>
#include <stdexcept>

#include "chromatag/io.hpp"
#include "chromatag/tool_support.hpp"
#include "io/tracking.hpp"

namespace chromatag {
namespace {

std::atomic<bool> cancelled{false};

// Plain atomics in a fixed array: request_cancel() reads them from a
// signal handler.
constexpr int kMaxChildren = 64;
std::atomic<pid_t> children[kMaxChildren];

std::mutex temporaries_mutex;
std::set<std::filesystem::path> temporaries;

// The guard's: one at a time.
std::atomic<bool> guarded{false};
pthread_t watcher_thread;
sigset_t mask_before;  // of the thread that made the guard
// SIGQUIT would dump core, and SIGHUP end the run: either left the
// temporaries behind, so they cancel as SIGINT does.
constexpr int kCancelSignals[] = {SIGINT, SIGTERM, SIGHUP, SIGQUIT};
struct sigaction before[std::size(kCancelSignals)];

sigset_t cancel_signals() {
    sigset_t set;
    sigemptyset(&set);
    for (const int sig : kCancelSignals) sigaddset(&set, sig);
    return set;
}

// Runs only in a thread that does not block the signals (one the program
// had before the guard) and hands the signal on to the watcher. Installed
// also so that a signal the program was started ignoring (SIGINT, in a
// background job) still comes: an ignored signal is never pending.
void hand_on(int sig) { pthread_kill(watcher_thread, sig); }

[[noreturn]] void end_program(int sig) noexcept {
    request_cancel();  // again: a child may have started since
    // Children told to stop may write a page more: give them up to two
    // seconds to be gone (the threads waiting for them reap them).
    for (int i = 0; i < 200 && io::children_running(); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(10));
    io::remove_temporaries();
    ::signal(sig, SIG_DFL);
    sigset_t one;
    sigemptyset(&one);
    sigaddset(&one, sig);
    pthread_sigmask(SIG_UNBLOCK, &one, nullptr);
    ::raise(sig);
    ::_exit(128 + sig);
}

}  // namespace

void request_cancel() noexcept {
    cancelled.store(true);
    io::stop_children();
}

bool cancel_requested() noexcept { return cancelled.load(); }

namespace io {

void track_child(pid_t pid) noexcept {
    for (auto& slot : children) {
        pid_t empty = 0;
        if (slot.compare_exchange_strong(empty, pid)) return;
    }
}

void forget_child(pid_t pid) noexcept {
    for (auto& slot : children) {
        pid_t expected = pid;
        if (slot.compare_exchange_strong(expected, 0)) return;
    }
}

void stop_children() noexcept {
    for (auto& slot : children)
        if (const pid_t pid = slot.load(); pid > 0) ::kill(pid, SIGTERM);
}

bool children_running() noexcept {
    for (auto& slot : children)
        if (slot.load() > 0) return true;
    return false;
}

void track_temporary(const std::filesystem::path& path) {
    std::lock_guard lock(temporaries_mutex);
    temporaries.insert(path);
}

void forget_temporary(const std::filesystem::path& path) noexcept {
    std::lock_guard lock(temporaries_mutex);
    temporaries.erase(path);
}

void remove_temporaries() noexcept {
    std::lock_guard lock(temporaries_mutex);
    for (const std::filesystem::path& p : temporaries) {
        std::error_code ec;
        std::filesystem::remove_all(p, ec);
    }
    temporaries.clear();
}

}  // namespace io

CancelGuard::CancelGuard(Policy policy) : policy_(policy) {
    if (guarded.exchange(true)) throw std::logic_error("a CancelGuard exists already");
    // Blocked here before the watcher starts: it and every thread started
    // after inherit the mask, so only sigwait below ever takes them.
    const sigset_t set = cancel_signals();
    pthread_sigmask(SIG_BLOCK, &set, &mask_before);
    try {
        watcher_ = std::thread([this] { watch(); });
    } catch (...) {
        pthread_sigmask(SIG_SETMASK, &mask_before, nullptr);
        guarded = false;
        throw;
    }
    watcher_thread = watcher_.native_handle();
    struct sigaction action {};
    action.sa_handler = hand_on;
    action.sa_flags = SA_RESTART;
    sigemptyset(&action.sa_mask);
    for (std::size_t i = 0; i < std::size(kCancelSignals); ++i) sigaction(kCancelSignals[i], &action, &before[i]);
}

CancelGuard::~CancelGuard() {
    retiring_ = true;
    // Wakes its sigwait, unless it is ending the program: that it finishes.
    if (policy_ == Policy::unwind || !signal_) pthread_kill(watcher_.native_handle(), SIGTERM);
    watcher_.join();
    for (std::size_t i = 0; i < std::size(kCancelSignals); ++i) sigaction(kCancelSignals[i], &before[i], nullptr);
    pthread_sigmask(SIG_SETMASK, &mask_before, nullptr);
    guarded = false;
}

void CancelGuard::watch() {
    const sigset_t set = cancel_signals();
    int sig = 0;
    if (sigwait(&set, &sig) != 0 || retiring_) return;
    signal_ = sig;
    request_cancel();
    // Unwinding, the program returns exit_status() itself; a second signal
    // does not wait for that.
    if (policy_ == Policy::unwind && (sigwait(&set, &sig) != 0 || retiring_)) return;
    end_program(sig);
}

}  // namespace chromatag
