#pragma once
// What a cancelled run stops and removes: the helper programs the library
// runs and the temporary files and folders it writes. Recorded here by
// their owners, from any thread; cleared again by them when they are done.
#include <sys/types.h>

#include <filesystem>

namespace chromatag::io {

// Lock-free, so that request_cancel() may signal them from a signal
// handler. A child with no free slot left is not tracked (it still runs).
void track_child(pid_t pid) noexcept;
void forget_child(pid_t pid) noexcept;
// Sends SIGTERM to every tracked child.
void stop_children() noexcept;
bool children_running() noexcept;

// Files staged for output and temporary folders, removed by CancelGuard
// when it ends the program. These take a lock: not for a signal handler.
void track_temporary(const std::filesystem::path& path);
void forget_temporary(const std::filesystem::path& path) noexcept;
void remove_temporaries() noexcept;

}  // namespace chromatag::io
