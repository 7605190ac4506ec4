#pragma once
// A helper program run in the background with its output in a log file,
// stopped with the run if the run is cancelled (request_cancel).
#include <sys/types.h>

#include <filesystem>
#include <string>
#include <vector>

namespace chromatag::io {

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
    // value that stopped it.
    int start_error() const { return start_error_; }
    // Waits for it to end: true if it exited with status 0.
    bool succeeded();

private:
    pid_t pid_ = -1;
    int start_error_ = 0;
    bool succeeded_ = false;
};

}  // namespace chromatag::io
