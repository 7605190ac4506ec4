#pragma once
// A helper program run in the background with its output in a log file,
// stopped with the run if the run is cancelled (request_cancel), and killed
// if the run dies without cleaning up (SIGKILL, a crash).
#include <sys/types.h>

#include <filesystem>
#include <string>
#include <vector>

namespace chromatag::io {

// The child is killed (PR_SET_PDEATHSIG, SIGKILL) when the thread that
// started it ends, which Linux counts as its parent's death. A ChildProcess
// is therefore waited for on the thread that made it: it cannot be copied or
// moved, its destructor waits, and every owner keeps it in scope (the PDF
// reader starts and waits for its Ghostscripts in one call). So the worker
// pool's short-lived threads may start children: a thread never ends while
// a child of its own runs, and the signal comes only when the process dies.
class ChildProcess {
public:
    // Starts argv[0], looked up on PATH, with no input, no signal blocked
    // and the default action for SIGINT and SIGTERM, whatever the calling
    // thread has. See start_error() for whether it started.
    ChildProcess(const std::vector<std::string>& argv, const std::filesystem::path& log);
    ~ChildProcess();  // waits for it, if no one has
    ChildProcess(const ChildProcess&) = delete;
    ChildProcess& operator=(const ChildProcess&) = delete;

    // 0 if it started; ECANCELED if the run is cancelled; else the errno
    // value that stopped it (ENOENT: no such program on PATH).
    int start_error() const { return start_error_; }
    pid_t pid() const { return pid_; }  // -1 once it has been waited for, or if it did not start
    // Waits for it to end: true if it exited with status 0.
    bool succeeded();

private:
    pid_t pid_ = -1;
    int start_error_ = 0;
    bool succeeded_ = false;
};

}  // namespace chromatag::io
