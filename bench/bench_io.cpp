// riftlab-bench io [--passes N] [FILES...]: cost of reading IMU logs (riftlab_log) per file, per line and per MB of
// text, for gzip files (the BROAD trials by default) and for the same logs as plain text, with the inflate-only cost
// of the same gzip files beside it: the reader's inflater (libdeflate) and zlib's (256 KiB blocks) for comparison.
// Files are in the page cache after the first pass; each figure is the median over the passes of the per-pass total,
// in the process's CPU time (every thread's: the reader parses large texts on two threads), and the same in wall
// time (the *_wall_* figures: what a caller waits).
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "app/common/atomic_file.hpp"
#include "bench/bench.hpp"
#include "tracker/log/log_reader.hpp"

namespace riftlab::bench {

namespace {

double processCpuS() {
    timespec ts{};
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

struct Cost {
    double cpu_s = 0.0;  // per pass, all files
    double wall_s = 0.0;
};

// Median over passes of one pass over all files; `one` returns false on a failure (reported by it).
Cost measure(int passes, const std::vector<std::string>& files, const std::function<bool(const std::string&)>& one) {
    std::vector<double> cpu, wall;
    for (int p = 0; p < passes; ++p) {
        const double c0 = processCpuS();
        const auto w0 = std::chrono::steady_clock::now();
        for (const std::string& f : files) {
            if (!one(f)) return {-1.0, -1.0};
        }
        wall.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count());
        cpu.push_back(processCpuS() - c0);
    }
    std::sort(cpu.begin(), cpu.end());
    std::sort(wall.begin(), wall.end());
    return {cpu[cpu.size() / 2], wall[wall.size() / 2]};
}

bool slurp(const std::string& path, std::string& out) {
    std::ifstream in(path, std::ios::binary);
    if (!in) return false;
    std::ostringstream ss;
    ss << in.rdbuf();
    out = ss.str();
    return true;
}

}  // namespace

int benchIo(const std::vector<std::string>& args) {
    int passes = 5;
    std::vector<std::string> files;
    for (std::size_t i = 0; i < args.size(); ++i) {
        if (args[i] == "--passes" && i + 1 < args.size()) {
            passes = std::max(1, std::atoi(args[++i].c_str()));
        } else if (args[i] == "-h" || args[i] == "--help") {
            std::cout << "usage: riftlab-bench io [--passes N] [FILES.csv.gz...]  (default: the BROAD trials)\n";
            return 0;
        } else {
            files.push_back(args[i]);
        }
    }
    if (files.empty()) {
        std::error_code ec;
        for (const auto& e : std::filesystem::directory_iterator(defaultBroadDir(), ec)) {
            if (e.path().string().ends_with(".csv.gz")) files.push_back(e.path().string());
        }
        std::sort(files.begin(), files.end());
        if (files.empty()) {
            std::cerr << "riftlab-bench io: no *.csv.gz in " << defaultBroadDir() << " (pass FILES...)\n";
            return 1;
        }
    }

    // The same logs as plain text, written once to a temporary folder, and the sizes of both.
    // A new folder under a random name (issue 27 item 11): never one planted in advance, and an unusable TMPDIR is
    // an error, not an abort.
    std::error_code tmp_ec;
    const std::filesystem::path tmp_parent = std::filesystem::temp_directory_path(tmp_ec);
    if (tmp_ec) {
        std::cerr << "riftlab-bench io: no temporary folder (TMPDIR): " << tmp_ec.message() << "\n";
        return 1;
    }
    Expected<std::string> tmp_dir = app::makeUniqueDir(tmp_parent.string(), "riftlab-bench-io-");
    if (!tmp_dir) {
        std::cerr << "riftlab-bench io: " << tmp_dir.error().message << "\n";
        return 1;
    }
    const std::filesystem::path tmp = *tmp_dir;
    struct RemoveAtExit {
        std::filesystem::path dir;
        ~RemoveAtExit() {
            std::error_code ec;
            std::filesystem::remove_all(dir, ec);
        }
    } remove_tmp{tmp};
    std::vector<std::string> plain;
    double text_mb = 0.0, gz_mb = 0.0;
    long lines = 0;
    for (const std::string& f : files) {
        std::string gz, text;
        if (!slurp(f, gz)) {
            std::cerr << "riftlab-bench io: cannot read " << f << "\n";
            return 1;
        }
        auto r = tracker::log::inflateGzipBlocks(gz, f, [&](std::string_view b) { text.append(b); });
        if (!r) {
            std::cerr << "riftlab-bench io: " << r.error().message << "\n";
            return 1;
        }
        gz_mb += static_cast<double>(gz.size()) / 1e6;
        text_mb += static_cast<double>(text.size()) / 1e6;
        lines += static_cast<long>(std::count(text.begin(), text.end(), '\n'));
        plain.push_back((tmp / (std::filesystem::path(f).filename().string() + ".csv")).string());
        if (auto ok = app::writeFileAtomic(plain.back(), text); !ok) {
            std::cerr << "riftlab-bench io: " << ok.error().message << "\n";
            return 1;
        }
    }

    std::size_t sink = 0;
    auto fail = [](const Error& e) {
        std::cerr << "riftlab-bench io: " << e.message << "\n";
        return false;
    };
    auto read_columns = [&](const std::string& f) {
        auto r = tracker::log::readImuLogColumns(f);
        if (!r) return fail(r.error());
        sink += r->size();
        return true;
    };
    auto read_records = [&](const std::string& f) {
        auto r = tracker::log::readImuLog(f);
        if (!r) return fail(r.error());
        sink += r->records.size();
        return true;
    };
    auto inflate_zlib = [&](const std::string& f) {
        std::string gz;
        if (!slurp(f, gz)) return false;
        auto r = tracker::log::inflateGzipBlocks(gz, f, [&](std::string_view b) { sink += b.size(); });
        return r ? true : fail(r.error());
    };
    auto read_bytes = [&](const std::string& f) {
        std::string text;
        if (!slurp(f, text)) return false;
        sink += text.size();
        return true;
    };

    const Cost gz_read = measure(passes, files, read_columns);
    const Cost gz_records = measure(passes, files, read_records);
    const Cost gz_inflate = measure(passes, files, inflate_zlib);
    const Cost pl_read = measure(passes, plain, read_columns);
    const Cost pl_bytes = measure(passes, plain, read_bytes);
    // The file read as the reader reads it (whole, into a block of 2 MiB pages), then inflated into another.
    auto inflate_reader = [&](const std::string& f) {
        std::ifstream in(f, std::ios::binary | std::ios::ate);
        if (!in) return false;
        const auto size = static_cast<std::size_t>(in.tellg());
        in.seekg(0);
        const auto block = tracker::log::hugePageBlock(size);
        char* gz = static_cast<char*>(block->allocate(size, 64));
        if (!in.read(gz, static_cast<std::streamsize>(size))) return false;
        auto r = tracker::log::inflateGzip(std::string_view(gz, size), f);
        if (!r) return fail(r.error());
        sink += r->size;
        return true;
    };
    const Cost gz_inflate_reader = measure(passes, files, inflate_reader);
    if (gz_read.cpu_s < 0 || gz_records.cpu_s < 0 || gz_inflate.cpu_s < 0 || pl_read.cpu_s < 0 || pl_bytes.cpu_s < 0) {
        return 1;
    }

    const double n = static_cast<double>(files.size());
    auto row = [&](const char* what, const Cost& c) {
        std::printf("%-34s %8.1f ms/file %7.3f us/line %6.2f ms/MB   (wall %.1f ms/file)\n", what, 1e3 * c.cpu_s / n,
                    1e6 * c.cpu_s / static_cast<double>(lines), 1e3 * c.cpu_s / text_mb, 1e3 * c.wall_s / n);
    };
    std::printf("files: %zu, lines: %ld, text %.1f MB, gzip %.1f MB; median of %d passes, CPU time of all threads\n",
                files.size(), lines, text_mb, gz_mb, passes);
    row("gzip read (columns)", gz_read);
    row("gzip read (records, readImuLog)", gz_records);
    row("gzip inflate only (libdeflate)", gz_inflate_reader);
    row("gzip inflate only (zlib, blocks)", gz_inflate);
    row("plain read (columns)", pl_read);
    row("plain file bytes only", pl_bytes);
    std::printf("gzip read / its inflate (libdeflate): %.2f CPU, %.2f wall; / zlib's inflate: %.2f CPU%s\n",
                gz_read.cpu_s / gz_inflate_reader.cpu_s, gz_read.wall_s / gz_inflate_reader.wall_s,
                gz_read.cpu_s / gz_inflate.cpu_s, sink == 1 ? " " : "");
    std::printf("io_gzip_zlib_inflate_ms_per_file=%.2f\n", 1e3 * gz_inflate.cpu_s / n);
    std::printf("io_plain_bytes_ms_per_mb=%.3f\n", 1e3 * pl_bytes.cpu_s / text_mb);
    std::printf("io_plain_read_us_per_line=%.3f\n", 1e6 * pl_read.cpu_s / static_cast<double>(lines));
    std::printf("io_plain_read_ms_per_mb=%.3f\n", 1e3 * pl_read.cpu_s / text_mb);
    std::printf("io_gzip_read_us_per_line=%.3f\n", 1e6 * gz_read.cpu_s / static_cast<double>(lines));
    std::printf("io_gzip_read_ms_per_mb=%.3f\n", 1e3 * gz_read.cpu_s / text_mb);
    std::printf("io_gzip_records_ms_per_file=%.2f\n", 1e3 * gz_records.cpu_s / n);
    std::printf("io_gzip_inflate_ms_per_file=%.2f\n", 1e3 * gz_inflate_reader.cpu_s / n);
    std::printf("io_gzip_read_ms_per_file=%.2f\n", 1e3 * gz_read.cpu_s / n);
    std::printf("io_gzip_read_over_inflate=%.3f\n", gz_read.cpu_s / gz_inflate_reader.cpu_s);
    std::printf("io_plain_read_wall_us_per_line=%.3f\n", 1e6 * pl_read.wall_s / static_cast<double>(lines));
    std::printf("io_gzip_inflate_wall_ms_per_file=%.2f\n", 1e3 * gz_inflate_reader.wall_s / n);
    std::printf("io_gzip_read_wall_ms_per_file=%.2f\n", 1e3 * gz_read.wall_s / n);
    std::printf("io_gzip_read_over_inflate_wall=%.3f\n", gz_read.wall_s / gz_inflate_reader.wall_s);
    return 0;
}

}  // namespace riftlab::bench
