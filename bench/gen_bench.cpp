// chromatag-bench-gen: how fast chromatag-gen writes sheets, against a plain
// OpenCV aruco loop, and whether its memory grows with the number of pages.
// See bench/README.md for what each figure means.
#include <fcntl.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <opencv2/aruco.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#ifndef CHROMATAG_GEN_PATH
#define CHROMATAG_GEN_PATH "chromatag-gen"
#endif

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

namespace {

constexpr int kFamilySize = 587;       // tag36h11
constexpr double kTagMm = 30.0;        // edge of the black border square: 8 cells
constexpr double kDpi = 600.0;
constexpr int kSmallCount = 100;
constexpr int kLargeCount = 5000;
constexpr double kLongRunSeconds = 30;  // a run this long is not repeated (5000 tags)

// Set by SIGINT/SIGTERM so the temp dir is still removed on Ctrl-C.
volatile sig_atomic_t g_stop = 0;
void on_signal(int) { g_stop = 1; }

struct Failure : std::runtime_error {
    using std::runtime_error::runtime_error;
};

void check_stop() {
    if (g_stop) throw Failure("interrupted");
}

// Removed on every way out of main, failures included.
struct TempDir {
    fs::path path;
    TempDir() {
        std::string tmpl = (fs::temp_directory_path() / "chromatag-bench-XXXXXX").string();
        if (!mkdtemp(tmpl.data())) throw Failure("cannot create a temp dir: " + std::string(std::strerror(errno)));
        path = tmpl;
    }
    ~TempDir() {
        std::error_code ec;
        fs::remove_all(path, ec);
        if (ec) std::fprintf(stderr, "warning: could not remove %s: %s\n", path.c_str(), ec.message().c_str());
    }
    TempDir(const TempDir&) = delete;
    TempDir& operator=(const TempDir&) = delete;
};

// A fresh, empty output folder per run, so no run pays for (or profits from)
// files a previous run left behind. Emptied outside the timed region.
fs::path fresh_dir(const fs::path& root, const std::string& name) {
    fs::path d = root / name;
    fs::remove_all(d);
    fs::create_directories(d);
    return d;
}

struct DirStats {
    std::size_t files = 0;
    std::uintmax_t bytes = 0;
};

DirStats dir_stats(const fs::path& d) {
    DirStats s;
    for (const auto& e : fs::recursive_directory_iterator(d))
        if (e.is_regular_file()) ++s.files, s.bytes += e.file_size();
    return s;
}

std::string read_file(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::ostringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

struct Proc {
    int exit_code = -1;  // -1 if killed by a signal
    int signal = 0;
    double seconds = 0;
    long maxrss_kib = 0;  // ru_maxrss from wait4: KiB on Linux
};

// fork/exec rather than system(): no shell in the timing or the RSS, and
// wait4 gives the child's own rusage. Output goes to files, never pipes, so
// a chatty child cannot block on a full pipe.
Proc spawn(const std::vector<std::string>& args, const fs::path& out_file, const fs::path& err_file) {
    std::vector<char*> argv;
    for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    const std::string out = out_file.string(), err = err_file.string();

    const auto t0 = Clock::now();
    const pid_t pid = fork();
    if (pid < 0) throw Failure("fork: " + std::string(std::strerror(errno)));
    if (pid == 0) {
        // Only async-signal-safe calls between fork and exec.
        signal(SIGINT, SIG_DFL);
        signal(SIGTERM, SIG_DFL);
        const int in_fd = open("/dev/null", O_RDONLY);
        const int out_fd = open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
        const int err_fd = open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
        if (in_fd < 0 || out_fd < 0 || err_fd < 0) _exit(127);
        dup2(in_fd, 0);
        dup2(out_fd, 1);
        dup2(err_fd, 2);
        execv(argv[0], argv.data());
        const char msg[] = "chromatag-bench-gen: exec failed\n";
        (void)!write(2, msg, sizeof msg - 1);
        _exit(127);
    }
    int status = 0;
    rusage ru{};
    bool forwarded = false;
    for (;;) {
        // A signal sent to this process alone still stops the child.
        if (g_stop && !forwarded) kill(pid, SIGTERM), forwarded = true;
        if (wait4(pid, &status, 0, &ru) >= 0) break;
        if (errno != EINTR) throw Failure("wait4: " + std::string(std::strerror(errno)));
    }
    Proc p;
    p.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
    p.maxrss_kib = ru.ru_maxrss;
    if (WIFEXITED(status)) p.exit_code = WEXITSTATUS(status);
    else if (WIFSIGNALED(status)) p.signal = WTERMSIG(status);
    return p;
}

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    const std::size_t n = v.size();
    return n % 2 ? v[n / 2] : (v[n / 2 - 1] + v[n / 2]) / 2;
}

std::string join(const std::vector<double>& v, const char* fmt, const char* unit) {
    std::string s;
    char buf[64];
    for (double x : v) {
        std::snprintf(buf, sizeof buf, fmt, x);
        s += (s.empty() ? "" : ", ") + std::string(buf) + unit;
    }
    return s;
}

struct Measure {
    std::vector<double> seconds, rss_kib;
    DirStats out;  // of the first run
    double time() const { return median(seconds); }
    double rss() const { return median(rss_kib); }
};

void print_measure(const Measure& m, bool with_rss, std::size_t tags) {
    std::printf("    wall time:  %.3f s median (runs: %s), %.2f ms/tag\n", m.time(),
                join(m.seconds, "%.3f", " s").c_str(), m.time() * 1000 / static_cast<double>(tags));
    if (with_rss)
        std::printf("    peak RSS:   %.0f KiB median = %.1f MiB (runs: %s)\n", m.rss(), m.rss() / 1024,
                    join(m.rss_kib, "%.0f", " KiB").c_str());
    std::printf("    output:     %zu files, %.1f MiB\n", m.out.files, static_cast<double>(m.out.bytes) / (1 << 20));
}

// --- 1. the baseline: one PNG per tag straight from OpenCV -------------------

Measure run_baseline(const fs::path& root, int repeats, int side_px) {
    const cv::Ptr<cv::aruco::Dictionary> dict = cv::aruco::getPredefinedDictionary(cv::aruco::DICT_APRILTAG_36h11);
    if (dict->bytesList.rows != kFamilySize)
        throw Failure("OpenCV's DICT_APRILTAG_36h11 has " + std::to_string(dict->bytesList.rows) + " markers, not " +
                      std::to_string(kFamilySize));
    Measure m;
    for (int r = 0; r < repeats; ++r) {
        const fs::path dir = fresh_dir(root, "baseline");
        char name[32];
        cv::Mat img;
        const auto t0 = Clock::now();
        for (int id = 0; id < kFamilySize; ++id) {
            check_stop();
            cv::aruco::drawMarker(dict, id, side_px, img, 1);
            std::snprintf(name, sizeof name, "tag-%03d.png", id);
            if (!cv::imwrite((dir / name).string(), img)) throw Failure("cv::imwrite failed for " + (dir / name).string());
        }
        m.seconds.push_back(std::chrono::duration<double>(Clock::now() - t0).count());
        if (r == 0) m.out = dir_stats(dir);
        fs::remove_all(dir);
    }
    return m;
}

// --- 2-4. chromatag-gen as a subprocess --------------------------------------

struct Gen {
    std::string path;
    fs::path root;
};

// Runs chromatag-gen `repeats` times with `args` (plus --out). Returns nothing
// if `unsupported_flag` is given and the program rejects it as a usage error.
std::optional<Measure> run_gen(const Gen& gen, std::vector<std::string> args, int repeats,
                               const char* unsupported_flag = nullptr, double once_if_longer = 0) {
    const fs::path err = gen.root / "gen-stderr.txt";
    Measure m;
    for (int r = 0; r < repeats; ++r) {
        check_stop();
        const fs::path dir = fresh_dir(gen.root, "gen");
        std::vector<std::string> argv = {gen.path};
        argv.insert(argv.end(), args.begin(), args.end());
        argv.insert(argv.end(), {"--out", dir.string()});
        const Proc p = spawn(argv, "/dev/null", err);
        check_stop();
        if (p.exit_code != 0) {
            const std::string text = read_file(err);
            // chromatag-gen uses exit code 2 for usage errors (docs/cli.md).
            if (unsupported_flag && p.exit_code == 2 && text.find(unsupported_flag) != std::string::npos)
                return std::nullopt;
            std::string cmd;
            for (const std::string& a : argv) cmd += (cmd.empty() ? "" : " ") + (a.size() > 200 ? a.substr(0, 200) + "..." : a);
            throw Failure("chromatag-gen " +
                          (p.signal ? "was killed by signal " + std::to_string(p.signal)
                                    : "exited with code " + std::to_string(p.exit_code)) +
                          "\n  command: " + cmd + "\n  its stderr:\n" + text);
        }
        m.seconds.push_back(p.seconds);
        m.rss_kib.push_back(static_cast<double>(p.maxrss_kib));
        if (r == 0) m.out = dir_stats(dir);
        // A silent no-op would otherwise pass as a very fast generator.
        if (m.out.files == 0) throw Failure("chromatag-gen exited 0 but wrote no files into " + dir.string());
        fs::remove_all(dir);
        if (r == 0 && repeats > 1 && once_if_longer > 0 && p.seconds > once_if_longer) {
            std::printf("    (1 run only: it took over %.0f s)\n", once_if_longer);
            break;
        }
    }
    return m;
}

// Item i = (i % 587):(i / 587 % 587): distinct A:B pairs, so `count` tags.
std::string paired_ids(int count) {
    std::string s;
    for (int i = 0; i < count; ++i)
        s += (i ? "," : "") + std::to_string(i % kFamilySize) + ":" + std::to_string(i / kFamilySize % kFamilySize);
    return s;
}

void print_ratio(const char* what, std::optional<double> ratio, const char* target, std::optional<bool> met,
                 const char* why_missing) {
    if (!ratio) std::printf("  %-34s %9s   target: %s (%s)\n", what, "n/a", target, why_missing);
    else
        std::printf("  %-34s %8.2fx   target: %s%s\n", what, *ratio, target,
                    !met ? "" : *met ? "  -> met" : "  -> NOT met");
}

void usage(const char* prog) {
    std::printf(
        "Usage: %s [--gen PATH] [--repeat N] [--quick]\n"
        "Times chromatag-gen against a plain OpenCV aruco loop and measures its peak RSS.\n"
        "  --gen PATH   chromatag-gen to measure (default: %s)\n"
        "  --repeat N   runs per measurement, median reported (default 3)\n"
        "  --quick      1 run per measurement, skip the 5000-tag run\n"
        "Temp files go under $TMPDIR (or /tmp) and are removed at the end.\n",
        prog, CHROMATAG_GEN_PATH);
}

// Long, and left so: the benchmark's procedure top to bottom (options, the
// aruco loop, each chromatag-gen run, the table), each step used once.
int run(int argc, char** argv) {
    std::string gen_path = CHROMATAG_GEN_PATH;
    int repeats = 3;
    bool quick = false;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        if (a == "-h" || a == "--help") {
            usage(argv[0]);
            return 0;
        } else if (a == "--gen" && i + 1 < argc) {
            gen_path = argv[++i];
        } else if (a == "--repeat" && i + 1 < argc) {
            char* end = nullptr;
            const long n = std::strtol(argv[++i], &end, 10);
            if (*end || n < 1 || n > 100) {
                std::fprintf(stderr, "chromatag-bench-gen: --repeat wants a whole number 1-100\n");
                return 2;
            }
            repeats = static_cast<int>(n);
        } else if (a == "--quick") {
            quick = true;
        } else {
            std::fprintf(stderr, "chromatag-bench-gen: unknown or incomplete option '%s'\n", a.c_str());
            usage(argv[0]);
            return 2;
        }
    }
    if (quick) repeats = 1;
    // execv does not search PATH: make the path absolute and check it up front.
    gen_path = fs::absolute(gen_path).string();
    if (access(gen_path.c_str(), X_OK) != 0) {
        std::fprintf(stderr, "chromatag-bench-gen: %s is not an executable (build it, or pass --gen PATH)\n",
                     gen_path.c_str());
        return 1;
    }

    struct sigaction sa{};
    sa.sa_handler = on_signal;  // no SA_RESTART: wait4 must return EINTR
    sigaction(SIGINT, &sa, nullptr);
    sigaction(SIGTERM, &sa, nullptr);

    const TempDir tmp;
    const Gen gen{gen_path, tmp.path};
    // Line-buffered progress even when piped to a file.
    std::setvbuf(stdout, nullptr, _IOLBF, 0);

    const int side_px = static_cast<int>(std::lround(kTagMm / 25.4 * kDpi));
    std::string version = "?";
    if (spawn({gen_path, "--version"}, tmp.path / "version.txt", "/dev/null").exit_code == 0) {
        version = read_file(tmp.path / "version.txt");
        version = version.substr(0, version.find('\n'));
    }
    std::printf("chromatag-bench-gen\n");
    std::printf("  chromatag-gen: %s (%s)\n", gen_path.c_str(), version.c_str());
    std::printf("  OpenCV %s, %ld cores, temp dir %s\n", CV_VERSION, sysconf(_SC_NPROCESSORS_ONLN), tmp.path.c_str());
    std::printf("  tag36h11, %d tags, %.0f mm at %.0f dpi = %d px black-border edge\n", kFamilySize, kTagMm, kDpi,
                side_px);
    std::printf("  %d run%s per measurement, median reported%s\n\n", repeats, repeats == 1 ? "" : "s",
                quick ? " (--quick: 5000-tag run skipped)" : "");

    const std::vector<std::string> common = {"--size", "3cm", "--dpi", "600", "--force", "-q"};
    auto with = [&](std::vector<std::string> v) {
        v.insert(v.end(), common.begin(), common.end());
        return v;
    };

    std::printf("[1] baseline: OpenCV aruco drawMarker + cv::imwrite PNG, %d files of %dx%d px\n", kFamilySize,
                side_px, side_px);
    const Measure base = run_baseline(tmp.path, repeats, side_px);
    print_measure(base, false, kFamilySize);

    // A forked child's ru_maxrss starts at what it inherits from this process
    // (measured after the baseline, as the runs below see it): /bin/true shows
    // that floor, so the figures below can be read against it.
    if (access("/bin/true", X_OK) == 0)
        std::printf("\n    RSS floor for the runs below: %ld KiB (peak RSS of /bin/true run the same way)\n",
                    spawn({"/bin/true"}, "/dev/null", "/dev/null").maxrss_kib);
    std::printf("\n[2] chromatag-gen --ids all (pdf, svg, png; A4 pages)\n");
    const Measure all = *run_gen(gen, with({"--ids", "all"}), repeats);
    print_measure(all, true, kFamilySize);

    std::printf("\n[3] chromatag-gen --ids all --per-tag --format png (one PNG per tag)\n");
    const std::optional<Measure> per_tag =
        run_gen(gen, with({"--ids", "all", "--per-tag", "--format", "png"}), repeats, "--per-tag");
    if (per_tag) print_measure(*per_tag, true, kFamilySize);
    else std::printf("    per-tag: not supported by this chromatag-gen\n");

    std::printf("\n[4] peak RSS against tag count (pdf, svg, png; ids A:B paired)\n");
    std::printf("  %d tags:\n", kSmallCount);
    const Measure small = *run_gen(gen, with({"--ids", paired_ids(kSmallCount)}), repeats);
    print_measure(small, true, kSmallCount);
    std::optional<Measure> large;
    if (!quick) {
        std::printf("  %d tags:\n", kLargeCount);
        large = run_gen(gen, with({"--ids", paired_ids(kLargeCount)}), repeats, nullptr, kLongRunSeconds);
        print_measure(*large, true, kLargeCount);
    }

    const double t1 = base.time();
    std::printf("\n== summary (medians) ==\n");
    std::printf("  %-34s %9.3f s\n", "[1] baseline, 587 PNGs", t1);
    std::printf("  %-34s %9.3f s   peak RSS %7.1f MiB\n", "[2] chromatag-gen, all formats", all.time(),
                all.rss() / 1024);
    if (per_tag)
        std::printf("  %-34s %9.3f s   peak RSS %7.1f MiB\n", "[3] chromatag-gen --per-tag, png", per_tag->time(),
                    per_tag->rss() / 1024);
    else std::printf("  %-34s %9s\n", "[3] chromatag-gen --per-tag, png", "not supported");
    std::printf("  %-34s %9.3f s   peak RSS %7.1f MiB\n", "[4] chromatag-gen, 100 tags", small.time(),
                small.rss() / 1024);
    if (large)
        std::printf("  %-34s %9.3f s   peak RSS %7.1f MiB\n", "[4] chromatag-gen, 5000 tags", large->time(),
                    large->rss() / 1024);
    else std::printf("  %-34s %9s\n", "[4] chromatag-gen, 5000 tags", "skipped (--quick)");
    print_ratio("time [2]/[1]:", all.time() / t1, "at most 2.5", all.time() / t1 <= 2.5, "");
    if (per_tag) print_ratio("time [3]/[1]:", per_tag->time() / t1, "at most 1.0", per_tag->time() / t1 <= 1.0, "");
    else print_ratio("time [3]/[1]:", std::nullopt, "at most 1.0", std::nullopt, "per-tag not supported");
    if (large)
        print_ratio("peak RSS [4] 5000 / 100 tags:", large->rss() / small.rss(),
                    "near 1 (memory does not grow with pages)", std::nullopt, "");
    else
        print_ratio("peak RSS [4] 5000 / 100 tags:", std::nullopt, "near 1 (memory does not grow with pages)",
                    std::nullopt, "skipped by --quick");
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    try {
        return run(argc, argv);
    } catch (const Failure& e) {
        std::fflush(stdout);
        std::fprintf(stderr, "chromatag-bench-gen: %s\n", e.what());
    } catch (const std::exception& e) {  // filesystem and OpenCV errors
        std::fflush(stdout);
        std::fprintf(stderr, "chromatag-bench-gen: error: %s\n", e.what());
    }
    return 1;
}
