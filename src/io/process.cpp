#include "io/process.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>

#include "chromatag/io.hpp"
#include "chromatag/tool_support.hpp"
#include "io/tracking.hpp"

extern char** environ;

namespace chromatag::io {
namespace {

// argv[0] as execvp would find it on PATH, looked up before the fork: the
// child of a threaded program may make only async-signal-safe calls.
std::string find_program(const std::string& name) {
    if (name.find('/') != std::string::npos) return name;
    const char* env = std::getenv("PATH");
    const std::string path = env && *env ? env : "/usr/local/bin:/usr/bin:/bin";
    for (std::size_t start = 0; start <= path.size();) {
        const std::size_t colon = std::min(path.find(':', start), path.size());
        const std::string dir = colon > start ? path.substr(start, colon - start) : ".";
        const std::string candidate = dir + "/" + name;
        struct stat st {};
        if (::stat(candidate.c_str(), &st) == 0 && S_ISREG(st.st_mode) && ::access(candidate.c_str(), X_OK) == 0)
            return candidate;
        start = colon + 1;
    }
    return {};
}

// In the child, before exec: async-signal-safe calls only. Reports a
// failure's errno on `report` (closed on exec when all went well).
[[noreturn]] void exec_child(const char* program, char* const* args, pid_t parent, int in, int out, int report) {
    // Dies with the thread that forked it. If that is gone already, the
    // signal was missed: the parent's pid is no longer ours.
    ::prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (::getppid() != parent) ::_exit(127);
    // Defaults before unblocking: the parent's handlers hand signals to a
    // thread this process does not have.
    struct sigaction dfl {};
    dfl.sa_handler = SIG_DFL;
    sigemptyset(&dfl.sa_mask);
    ::sigaction(SIGINT, &dfl, nullptr);
    ::sigaction(SIGTERM, &dfl, nullptr);
    sigset_t none;
    sigemptyset(&none);
    ::sigprocmask(SIG_SETMASK, &none, nullptr);
    if (::dup2(in, STDIN_FILENO) >= 0 && ::dup2(out, STDOUT_FILENO) >= 0 && ::dup2(out, STDERR_FILENO) >= 0)
        ::execve(program, args, environ);
    const int e = errno;
    [[maybe_unused]] const ssize_t n = ::write(report, &e, sizeof e);
    ::_exit(127);
}

// Forks and execs; the child's pid, or -1 with errno set.
pid_t spawn(const std::string& program, const std::vector<std::string>& argv, const std::filesystem::path& log) {
    std::vector<char*> args;
    for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    // Opened here, close-on-exec, so that other threads' children never inherit them.
    const int in = ::open("/dev/null", O_RDONLY | O_CLOEXEC);
    const int out = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0600);
    int report[2] = {-1, -1};
    pid_t pid = -1;
    int error = 0;
    if (in < 0 || out < 0 || ::pipe2(report, O_CLOEXEC) != 0) {
        error = errno;
    } else {
        const pid_t parent = ::getpid();
        pid = ::fork();
        if (pid == 0) exec_child(program.c_str(), args.data(), parent, in, out, report[1]);
        if (pid < 0) error = errno;
    }
    for (int fd : {in, out, report[1]})
        if (fd >= 0) ::close(fd);
    if (pid > 0) {
        // Nothing to read once exec has closed the pipe; an errno if it failed.
        int e = 0;
        ssize_t n;
        while ((n = ::read(report[0], &e, sizeof e)) < 0 && errno == EINTR) {
        }
        if (n == static_cast<ssize_t>(sizeof e)) {
            while (::waitpid(pid, nullptr, 0) < 0 && errno == EINTR) {
            }
            pid = -1, error = e;
        }
    }
    if (report[0] >= 0) ::close(report[0]);
    errno = error;
    return pid;
}

}  // namespace

ChildProcess::ChildProcess(const std::vector<std::string>& argv, const std::filesystem::path& log) {
    if (cancel_requested()) {
        start_error_ = ECANCELED;
        return;
    }
    const std::string program = argv.empty() ? std::string() : find_program(argv[0]);
    if (program.empty()) {
        start_error_ = ENOENT;
        return;
    }
    pid_ = spawn(program, argv, log);
    if (pid_ < 0) {
        start_error_ = errno != 0 ? errno : ECHILD;
        return;
    }
    track_child(pid_);
    // A cancel between the check above and the tracking did not see it.
    if (cancel_requested()) ::kill(pid_, SIGTERM);
}

ChildProcess::~ChildProcess() { succeeded(); }

bool ChildProcess::succeeded() {
    if (pid_ < 0) return succeeded_;
    // Forgotten once it has ended but before it is reaped, so that a cancel
    // never signals its number after the system gives it to another process.
    siginfo_t info{};
    while (::waitid(P_PID, static_cast<id_t>(pid_), &info, WEXITED | WNOWAIT) < 0 && errno == EINTR) {
    }
    forget_child(pid_);
    int status = 0;
    while (::waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
    }
    pid_ = -1;
    succeeded_ = WIFEXITED(status) && WEXITSTATUS(status) == 0;
    return succeeded_;
}

}  // namespace chromatag::io
