// What touches the operating system: outputs that replace only regular
// files, temporary folders a dead run leaves, children that die with it.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <fstream>
#include <thread>

#include "chromatag/io.hpp"
#include "chromatag/tool_support.hpp"
#include "io/process.hpp"
#include "io/temp_folder.hpp"
#include "temp_dir.hpp"
#include "throws.hpp"

using namespace chromatag;

namespace {

bool fifo_at(const std::filesystem::path& p) { return std::filesystem::is_fifo(std::filesystem::symlink_status(p)); }

// The reason of the OutputError `f` throws; other if it throws none.
template <typename F>
OutputError::Reason output_error(F&& f, std::string* what = nullptr) {
    try {
        f();
    } catch (const OutputError& e) {
        if (what) *what = e.what();
        return e.reason();
    }
    ADD_FAILURE() << "no OutputError";
    return OutputError::Reason::other;
}

// Whether process `pid` has ended (gone, or a zombie no one reaps yet).
bool ended(pid_t pid) {
    std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
    std::string line;
    if (!std::getline(stat, line)) return true;
    const auto close = line.rfind(')');
    return close != std::string::npos && line.size() > close + 2 && line[close + 2] == 'Z';
}

bool ends_within(pid_t pid, std::chrono::milliseconds limit) {
    for (auto t = std::chrono::steady_clock::now(); std::chrono::steady_clock::now() - t < limit;) {
        if (ended(pid)) return true;
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return ended(pid);
}

// The names in `dir`, sorted.
std::vector<std::string> names_in(const std::filesystem::path& dir) {
    std::vector<std::string> names;
    for (const auto& e : std::filesystem::directory_iterator(dir)) names.push_back(e.path().filename().string());
    std::sort(names.begin(), names.end());
    return names;
}

}  // namespace

TEST(AtomicFileSet, NeverReplacesWhatIsNotARegularFile) {
    TempDir dir;
    ASSERT_EQ(::mkfifo((dir / "fifo").c_str(), 0600), 0);
    std::ofstream(dir / "target") << "keep";
    std::filesystem::create_symlink(dir / "target", dir / "link");
    std::filesystem::create_symlink(dir / "nowhere", dir / "dangling");
    std::filesystem::create_directory(dir / "folder");
    for (const bool force : {false, true})
        for (const char* name : {"fifo", "link", "dangling", "folder"}) {
            AtomicFileSet files(force);
            std::string what;
            EXPECT_EQ(output_error([&] { files.add(dir / name, std::string("new")); }, &what),
                      OutputError::Reason::not_regular)
                << name << (force ? " with force" : "");
            EXPECT_NE(what.find((dir / name).string() + " is a"), std::string::npos) << what;
            EXPECT_NE(what.find("not a regular file"), std::string::npos) << what;
        }
    EXPECT_TRUE(fifo_at(dir / "fifo"));
    EXPECT_TRUE(std::filesystem::is_symlink(dir / "link"));
    EXPECT_TRUE(std::filesystem::is_symlink(dir / "dangling"));
    std::string kept;
    std::getline(std::ifstream(dir / "target"), kept);
    EXPECT_EQ(kept, "keep");
    EXPECT_EQ(output_error([] { AtomicFileSet(true).reserve("/dev/null"); }), OutputError::Reason::not_regular);
    // Only what was there before: no temporary left.
    std::size_t entries = 0;
    for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(dir.path())) ++entries;
    EXPECT_EQ(entries, 5u);
}

TEST(AtomicFileSet, ForceStillReplacesARegularFile) {
    TempDir dir;
    std::ofstream(dir / "a.txt") << "old";
    AtomicFileSet files(true);
    files.add(dir / "a.txt", std::string("new"));
    files.commit();
    std::string now;
    std::getline(std::ifstream(dir / "a.txt"), now);
    EXPECT_EQ(now, "new");
}

// A FIFO that appears after the file was staged is refused at the commit,
// and nothing of the set is placed.
TEST(AtomicFileSet, CommitLooksAgainBeforeReplacing) {
    TempDir dir;
    AtomicFileSet files(true);
    files.add(dir / "a.txt", std::string("one"));
    files.add(dir / "b.txt", std::string("two"));
    ASSERT_EQ(::mkfifo((dir / "b.txt").c_str(), 0600), 0);
    EXPECT_EQ(output_error([&] { files.commit(); }), OutputError::Reason::not_regular);
    EXPECT_FALSE(std::filesystem::exists(dir / "a.txt"));
    EXPECT_TRUE(fifo_at(dir / "b.txt"));
}

// All or nothing without --force: a file that appears at the last path
// after the set was staged makes the commit fail, and the files already
// moved into place go again; what appeared is left alone, and no staging.
TEST(AtomicFileSet, AFailedCommitTakesBackWhatItPlaced) {
    TempDir dir;
    AtomicFileSet files(false);
    files.add(dir / "a.txt", std::string("one"));
    files.add(dir / "b.txt", std::string("two"));
    std::ofstream(dir / "b.txt") << "someone else's";
    EXPECT_TRUE(throws<OutputError>([&] { files.commit(); }, "cannot move " + (dir / "b.txt").string() + " into place"));
    EXPECT_FALSE(std::filesystem::exists(dir / "a.txt")) << "placed, then left behind";
    std::string b;
    std::getline(std::ifstream(dir / "b.txt"), b);
    EXPECT_EQ(b, "someone else's");
}

// A set stages in one hidden folder of the output folder, and a run killed
// while staging leaves that one folder, which the next set there removes.
TEST(AtomicFileSet, AKilledRunsStagingFolderIsRemovedByTheNext) {
    TempDir dir;
    const pid_t child = ::fork();
    ASSERT_GE(child, 0);
    if (child == 0) {
        auto* files = new AtomicFileSet(false);  // never destroyed: the run dies
        for (int i = 0; i < 12; ++i) files->add(dir / ("sheet-p" + std::to_string(i) + ".png"), std::string("page"));
        ::_exit(0);
    }
    ::waitpid(child, nullptr, 0);
    const std::vector<std::string> left = names_in(dir.path());
    ASSERT_EQ(left.size(), 1u);
    EXPECT_EQ(left[0].rfind(".chromatag-staging-", 0), 0u) << left[0];
    AtomicFileSet files(false);
    files.add(dir / "a.txt", std::string("new"));
    files.commit();
    EXPECT_EQ(names_in(dir.path()), std::vector<std::string>{"a.txt"});
}

// An output that is one of the run's inputs is refused, with force too, by
// whatever path names it.
TEST(AtomicFileSet, NeverWritesOverAnInput) {
    TempDir dir;
    std::ofstream(dir / "my.icc") << "profile";
    std::filesystem::create_symlink(dir / "my.icc", dir / "link.icc");
    for (const bool force : {false, true})
        for (const std::filesystem::path& out : {dir / "my.icc", dir / "link.icc", dir.path() / "." / "my.icc"}) {
            AtomicFileSet files(force);
            files.protect(dir / "my.icc");
            std::string what;
            output_error([&] { files.add(out, std::string("manifest")); }, &what);
            EXPECT_NE(what.find(out.string() + " is one of the run's inputs (" + (dir / "my.icc").string() + ")"), std::string::npos)
                << what;
        }
    std::string kept;
    std::getline(std::ifstream(dir / "my.icc"), kept);
    EXPECT_EQ(kept, "profile");
    AtomicFileSet files(true);
    files.protect(dir / "my.icc");
    files.add(dir / "other.json", std::string("{}"));  // any other file is written
    EXPECT_EQ(files.commit().size(), 1u);
}

TEST(OutputName, RefusesControlCharacters) {
    for (const std::string& name : {std::string("a\nb"), std::string("a\x1b[31m"), std::string("tab\there"), std::string("del\x7f")}) {
        try {
            check_output_name(name);
            ADD_FAILURE() << "accepted a control character";
        } catch (const std::invalid_argument& e) {
            EXPECT_NE(std::string(e.what()).find("bad output name: a control character (0x"), std::string::npos) << e.what();
        }
    }
    EXPECT_NO_THROW(check_output_name("sheet é"));
}

// Inputs read whole: a FIFO or a device is refused before it is opened (it
// would block, or never end), and a file past the cap before it is read.
TEST(InputText, RefusesFifosDevicesAndHugeFiles) {
    TempDir dir;
    ASSERT_EQ(::mkfifo((dir / "fifo").c_str(), 0600), 0);
    std::filesystem::create_symlink(dir / "fifo", dir / "link-to-fifo");
    const auto error = [](const std::filesystem::path& p) {
        try {
            read_input_text(p, "board description");
        } catch (const ReadError& e) {
            return std::string(e.what());
        }
        return std::string("no error");
    };
    EXPECT_EQ(error(dir / "fifo"), (dir / "fifo").string() + ": is a FIFO, not a regular file");
    EXPECT_EQ(error(dir / "link-to-fifo"), (dir / "link-to-fifo").string() + ": is a FIFO, not a regular file");
    EXPECT_EQ(error("/dev/zero"), "/dev/zero: is a device, not a regular file");
    std::ofstream(dir / "huge.json").close();
    std::filesystem::resize_file(dir / "huge.json", kMaxInputTextBytes + 1);  // sparse: nothing is written
    EXPECT_EQ(error(dir / "huge.json"), (dir / "huge.json").string() + ": " + std::to_string(kMaxInputTextBytes + 1) +
                                            " bytes, too large for a board description (at most 16 MB)");
}

TEST(TempFolder, HoldsItsLockWhileItLives) {
    std::filesystem::path made;
    {
        io::TempFolder folder;
        ASSERT_TRUE(folder.create("chromatag-iotest"));
        made = folder.path();
        const int fd = ::open((made / io::kTempLockName).c_str(), O_RDWR);
        ASSERT_GE(fd, 0);
        EXPECT_NE(::flock(fd, LOCK_EX | LOCK_NB), 0) << "the lock is free while the folder lives";
        ::close(fd);
        EXPECT_EQ(io::remove_stale_temp_folders(made.parent_path(), "chromatag-iotest"), 0u);
        EXPECT_TRUE(std::filesystem::is_directory(made));
    }
    EXPECT_FALSE(std::filesystem::exists(made));
}

// A run that dies without cleaning up leaves its folder; the lock it held
// went with it, so the next sweep removes it.
TEST(TempFolder, ADeadRunsFolderIsRemovedByTheNext) {
    TempDir tmp;
    const pid_t child = ::fork();
    ASSERT_GE(child, 0);
    if (child == 0) {
        ::setenv("TMPDIR", tmp.path().c_str(), 1);
        auto* folder = new io::TempFolder;  // never destroyed: the run dies
        std::ofstream(tmp / "made") << (folder->create("chromatag-iotest") ? folder->path().string() : "");
        ::_exit(0);
    }
    ::waitpid(child, nullptr, 0);
    std::string left;
    std::getline(std::ifstream(tmp / "made"), left);
    ASSERT_FALSE(left.empty());
    ASSERT_TRUE(std::filesystem::exists(std::filesystem::path(left) / io::kTempLockName));
    EXPECT_EQ(io::remove_stale_temp_folders(tmp.path(), "chromatag-iotest"), 1u);
    EXPECT_FALSE(std::filesystem::exists(left));
}

// Only folders the toolkit made: its name, its lock file, not a link, and
// no lock held.
TEST(TempFolder, ASweepRemovesNothingElse) {
    TempDir tmp;
    const auto folder_with_lock = [](const std::filesystem::path& p) {
        std::filesystem::create_directory(p);
        std::ofstream(p / io::kTempLockName);
    };
    folder_with_lock(tmp / "chromatag-iotest-aaaaaa");  // stale
    std::filesystem::create_directory(tmp / "chromatag-iotest-nolock");
    folder_with_lock(tmp / "chromatag-iotest-toolong1");
    folder_with_lock(tmp / "other-prefix-abcdef");
    folder_with_lock(tmp / "target");
    std::filesystem::create_directory_symlink(tmp / "target", tmp / "chromatag-iotest-linked");
    std::ofstream(tmp / "chromatag-iotest-plainf");
    folder_with_lock(tmp / "chromatag-iotest-locked");
    const int held = ::open((tmp / "chromatag-iotest-locked" / io::kTempLockName).c_str(), O_RDWR);
    ASSERT_EQ(::flock(held, LOCK_EX), 0);
    EXPECT_EQ(io::remove_stale_temp_folders(tmp.path(), "chromatag-iotest"), 1u);
    ::close(held);
    EXPECT_FALSE(std::filesystem::exists(tmp / "chromatag-iotest-aaaaaa"));
    for (const char* kept : {"chromatag-iotest-nolock", "chromatag-iotest-toolong1", "other-prefix-abcdef",
                             "target/chromatag.lock", "chromatag-iotest-linked", "chromatag-iotest-plainf",
                             "chromatag-iotest-locked/chromatag.lock"})
        EXPECT_TRUE(std::filesystem::exists(std::filesystem::symlink_status(tmp / kept))) << kept;
}

TEST(ChildProcess, RunsAProgramFromPath) {
    TempDir dir;
    io::ChildProcess ok({"true"}, dir / "log");
    EXPECT_EQ(ok.start_error(), 0);
    EXPECT_TRUE(ok.succeeded());
    io::ChildProcess fails({"false"}, dir / "log");
    EXPECT_EQ(fails.start_error(), 0);
    EXPECT_FALSE(fails.succeeded());
    io::ChildProcess echo({"sh", "-c", "echo said; echo also >&2"}, dir / "log");
    EXPECT_TRUE(echo.succeeded());
    std::ifstream log(dir / "log");
    std::string first, second;
    std::getline(log, first);
    std::getline(log, second);
    EXPECT_EQ(first + "," + second, "said,also");
}

TEST(ChildProcess, AMissingProgramDoesNotStart) {
    TempDir dir;
    io::ChildProcess missing({"chromatag-no-such-program"}, dir / "log");
    EXPECT_EQ(missing.start_error(), ENOENT);
    EXPECT_FALSE(missing.succeeded());
    std::ofstream(dir / "script") << "#!/bin/sh\n";  // not executable
    io::ChildProcess not_executable({(dir / "script").string()}, dir / "log");
    EXPECT_EQ(not_executable.start_error(), EACCES);
}

// SIGKILL leaves no one to stop the helpers: they die with the run.
TEST(ChildProcess, DiesWithTheRunThatStartedIt) {
    TempDir dir;
    int pipe_fds[2];
    ASSERT_EQ(::pipe(pipe_fds), 0);
    const pid_t run = ::fork();
    ASSERT_GE(run, 0);
    if (run == 0) {
        io::ChildProcess sleeper({"sleep", "600"}, dir / "log");
        const pid_t pid = sleeper.pid();
        [[maybe_unused]] const ssize_t n = ::write(pipe_fds[1], &pid, sizeof pid);
        ::pause();
        ::_exit(0);
    }
    pid_t sleeper = -1;
    ASSERT_EQ(::read(pipe_fds[0], &sleeper, sizeof sleeper), static_cast<ssize_t>(sizeof sleeper));
    ::close(pipe_fds[0]);
    ::close(pipe_fds[1]);
    ASSERT_GT(sleeper, 0);
    EXPECT_FALSE(ended(sleeper));
    ::kill(run, SIGKILL);
    ::waitpid(run, nullptr, 0);
    // The kernel ends it at once; the bound only keeps a broken build from
    // hanging, far inside the sleeper's own 600 s.
    EXPECT_TRUE(ends_within(sleeper, std::chrono::milliseconds(60000)));
    if (!ended(sleeper)) ::kill(sleeper, SIGKILL);
}
