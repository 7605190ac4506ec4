#include "chromatag/io.hpp"
#include "chromatag/tool_support.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

#include "io/temp_folder.hpp"

namespace chromatag {
namespace {

constexpr const char* kStagingPrefix = ".chromatag-staging";

std::string why() { return std::strerror(errno); }

void write_all(int fd, std::span<const std::uint8_t> bytes, const std::filesystem::path& path) {
    std::size_t done = 0;
    while (done < bytes.size()) {
        ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
        if (n < 0 && errno == EINTR) continue;
        if (n < 0) throw OutputError("cannot write " + path.string() + ": " + why());
        done += static_cast<std::size_t>(n);
    }
}

// What stands at `path`, if it is not a regular file: "a FIFO", ...; empty
// when nothing is there or a regular file is (or it cannot be looked at:
// writing it will say why).
std::string not_regular(const std::filesystem::path& path) {
    struct stat st {};
    if (::lstat(path.c_str(), &st) != 0 || S_ISREG(st.st_mode)) return {};
    if (S_ISLNK(st.st_mode)) return "a symbolic link";
    if (S_ISDIR(st.st_mode)) return "a folder";
    if (S_ISFIFO(st.st_mode)) return "a FIFO";
    if (S_ISSOCK(st.st_mode)) return "a socket";
    return "a device";
}

void check_regular(const std::filesystem::path& path) {
    if (const std::string what = not_regular(path); !what.empty())
        throw OutputError(path.string() + " is " + what + ", not a regular file: it is never replaced",
                          OutputError::Reason::not_regular);
}

}  // namespace

void check_output_name(std::string_view name) {
    if (name.empty() || name.find('/') != std::string_view::npos || name.front() == '.')
        throw std::invalid_argument("bad output name '" + std::string(name) + "' (a plain file name, without folders)");
    // A newline or an escape in a file name breaks every listing and script that shows it.
    for (std::size_t i = 0; i < name.size(); ++i)
        if (const auto c = static_cast<unsigned char>(name[i]); c < 0x20 || c == 0x7f) {
            char code[8];
            std::snprintf(code, sizeof code, "0x%02x", c);
            throw std::invalid_argument("bad output name: a control character (" + std::string(code) + ") at byte " +
                                        std::to_string(i + 1) + " (a plain file name, without control characters)");
        }
    if (name.size() > kMaxOutputName)
        throw std::invalid_argument("output name '" + std::string(name.substr(0, 40)) + "...' is " + std::to_string(name.size()) +
                                    " bytes long; at most " + std::to_string(kMaxOutputName) +
                                    " (a file name takes 255, and page numbers and extensions are added)");
}

void check_output_folder(const std::filesystem::path& dir) {
    if (dir.empty()) throw std::invalid_argument("no output folder given (an empty path)");
}

void ensure_directory(const std::filesystem::path& dir) {
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    if (ec) throw OutputError("cannot create output folder " + dir.string() + ": " + ec.message());
    if (!std::filesystem::is_directory(dir)) throw OutputError("output path " + dir.string() + " is not a folder");
    if (::access(dir.c_str(), W_OK) != 0) throw OutputError("output folder " + dir.string() + " is not writable: " + why());
}

AtomicFileSet::AtomicFileSet(bool force) : force_(force) {}

// The staging folders go with what is left in them (uncommitted files).
AtomicFileSet::~AtomicFileSet() = default;

void AtomicFileSet::add(const std::filesystem::path& path, const std::string& text) {
    add(path, std::span(reinterpret_cast<const std::uint8_t*>(text.data()), text.size()));
}

void AtomicFileSet::check_not_input(const std::filesystem::path& path) const {
    std::error_code ec;
    for (const std::filesystem::path& input : inputs_)
        if (std::filesystem::exists(path, ec) && std::filesystem::equivalent(path, input, ec))
            throw OutputError(path.string() + " is one of the run's inputs (" + input.string() + "): it is never written over");
}

void AtomicFileSet::reserve(const std::filesystem::path& path) {
    check_not_input(path);
    std::error_code ec;
    const std::filesystem::path key = std::filesystem::weakly_canonical(std::filesystem::absolute(path), ec);
    if (!claimed_.insert(ec ? path : key).second) throw OutputError("two outputs would be written to " + path.string());
    check_regular(path);
    if (!force_ && std::filesystem::exists(path))
        throw OutputError(path.string() + " already exists", OutputError::Reason::exists);
}

void AtomicFileSet::add(const std::filesystem::path& path, std::span<const std::uint8_t> bytes) {
    if (cancel_requested()) throw OutputError("interrupted: nothing was written");
    std::error_code ec;
    const std::filesystem::path canonical = std::filesystem::weakly_canonical(std::filesystem::absolute(path), ec);
    const std::filesystem::path& key = ec ? path : canonical;
    if (!claimed_.count(key)) reserve(path);
    check_not_input(path);  // again: protect() may have come after reserve()
    if (!written_.insert(key).second) throw OutputError("two outputs would be written to " + path.string());
    // One staging folder a set and folder: a killed run leaves one thing,
    // which the next run removes. In the file's own folder, so that the
    // rename into place stays on one file system.
    const std::filesystem::path dir = path.parent_path().empty() ? "." : path.parent_path();
    std::unique_ptr<io::TempFolder>& staging = staging_folders_[dir];
    if (!staging) {
        auto folder = std::make_unique<io::TempFolder>();
        if (!folder->create(kStagingPrefix, dir))
            throw OutputError("cannot create a file in " + path.parent_path().string() + ": " + why());
        staging = std::move(folder);
    }
    const std::filesystem::path temp = *staging / ("." + path.filename().string());  // never its lock file's name
    int fd = ::open(temp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC | O_NOFOLLOW, 0600);
    if (fd < 0) throw OutputError("cannot create a file in " + path.parent_path().string() + ": " + why());
    staged_.push_back({temp, path});
    try {
        write_all(fd, bytes, path);
        // No fsync: the rename makes a file appear whole; durability across
        // a power cut is not worth a disk flush per tag file.
        if (::fchmod(fd, 0644) != 0) throw OutputError("cannot write " + path.string() + ": " + why());
    } catch (...) {
        ::close(fd);
        throw;
    }
    if (::close(fd) != 0) throw OutputError("cannot write " + path.string() + ": " + why());
}

std::vector<std::filesystem::path> AtomicFileSet::commit() {
    if (cancel_requested()) throw OutputError("interrupted: nothing was written");
    // With force a rename replaces whatever is there: look again, all first.
    for (const Staged& s : staged_) check_regular(s.final);
    std::vector<std::filesystem::path> done;
    for (const Staged& s : staged_) {
        // Without force, refuse to replace a file that appeared meanwhile.
        const int rc = force_ ? ::rename(s.temp.c_str(), s.final.c_str())
                              : ::renameat2(AT_FDCWD, s.temp.c_str(), AT_FDCWD, s.final.c_str(), RENAME_NOREPLACE);
        if (rc != 0) {
            const std::string problem = "cannot move " + s.final.string() + " into place: " + why();
            // All or nothing: without force what was placed was new, so it goes.
            if (!force_)
                for (const auto& placed : done) ::unlink(placed.c_str());
            throw OutputError(problem + (force_ || done.empty() ? "" : " (nothing was written)"));
        }
        done.push_back(s.final);
    }
    staged_.clear();
    staging_folders_.clear();
    return done;
}

}  // namespace chromatag
