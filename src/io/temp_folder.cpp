#include "io/temp_folder.hpp"

#include <fcntl.h>
#include <stdlib.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <mutex>
#include <set>

#include "io/tracking.hpp"

namespace chromatag::io {
namespace {

constexpr std::size_t kSuffix = 7;  // "-XXXXXX", as mkdtemp fills it in

// Locks `dir`'s lock file: made under another name, locked, then renamed,
// so that no sweep ever finds it under its name unlocked. Its descriptor,
// or -1.
int lock_folder(const std::filesystem::path& dir) {
    const std::filesystem::path making = dir / (std::string(kTempLockName) + ".new");
    const int fd = ::open(making.c_str(), O_RDWR | O_CREAT | O_EXCL | O_CLOEXEC | O_NOFOLLOW, 0600);
    if (fd < 0) return -1;
    if (::flock(fd, LOCK_EX | LOCK_NB) != 0 || ::rename(making.c_str(), (dir / kTempLockName).c_str()) != 0) {
        ::close(fd);
        return -1;
    }
    return fd;
}

// Whether `dir` is a dead run's folder: then it is removed, under its lock.
bool remove_if_stale(const std::filesystem::path& dir) {
    struct stat st {};
    if (::lstat(dir.c_str(), &st) != 0 || !S_ISDIR(st.st_mode) || st.st_uid != ::geteuid()) return false;
    const int fd = ::open((dir / kTempLockName).c_str(), O_RDWR | O_NOFOLLOW | O_CLOEXEC);
    if (fd < 0) return false;
    bool removed = false;
    if (::fstat(fd, &st) == 0 && S_ISREG(st.st_mode) && ::flock(fd, LOCK_EX | LOCK_NB) == 0) {
        std::error_code ec;
        removed = std::filesystem::remove_all(dir, ec) > 0 && !ec;
    }
    ::close(fd);
    return removed;
}

// Once a process for each prefix and folder: a sweep reads the whole folder.
bool first_for(const std::string& prefix) {
    static std::mutex mutex;
    static std::set<std::string> swept;
    std::lock_guard lock(mutex);
    return swept.insert(prefix).second;
}

}  // namespace

std::size_t remove_stale_temp_folders(const std::filesystem::path& parent, const std::string& prefix) {
    std::size_t removed = 0;
    std::error_code ec;
    for (std::filesystem::directory_iterator it(parent, ec), end; !ec && it != end; it.increment(ec)) {
        const std::string name = it->path().filename().string();
        if (name.size() == prefix.size() + kSuffix && name.compare(0, prefix.size() + 1, prefix + "-") == 0)
            removed += remove_if_stale(it->path());
    }
    return removed;
}

bool TempFolder::create(const std::string& prefix, const std::filesystem::path& parent) {
    if (first_for(std::filesystem::absolute(parent).string() + "\n" + prefix)) remove_stale_temp_folders(parent, prefix);
    std::string name = (parent / (prefix + "-XXXXXX")).string();
    if (!::mkdtemp(name.data())) return false;
    lock_ = lock_folder(name);
    if (lock_ < 0) {
        const int error = errno;
        std::error_code ec;
        std::filesystem::remove_all(name, ec);
        errno = error;
        return false;
    }
    path_ = name;
    track_temporary(path_);
    return true;
}

TempFolder::~TempFolder() {
    if (path_.empty()) return;
    // Still locked while it goes: no sweep takes it for a dead run's.
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
    forget_temporary(path_);
    ::close(lock_);
}

}  // namespace chromatag::io
