// The block reader against the reader it replaced (tests/tracker/log/reference_imu_log.cpp, commit b28426b): on
// generated logs of both formats, plain and gzip, whole and mutated, it must give the same log to the last bit or the
// same error (code and message); fed in blocks of any size, the parser must give what it gives on the whole text.
#include <algorithm>
#include <catch2/catch.hpp>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "tests/tracker/log/gzip_for_tests.hpp"
#include "tests/tracker/log/reference_imu_log.hpp"
#include "tracker/log/log_parser.hpp"
#include "tracker/log/log_reader.hpp"
#include "tracker/log/log_writer.hpp"

using namespace riftlab;
using namespace riftlab::tracker;
using namespace riftlab::tracker::log;

namespace {

using riftlab::tests::gzip;

// A number as some writer might print it: shortest, fixed, exponent, padded, with '+', or a special value.
std::string number(std::mt19937& rnd, double x) {
    char buf[64];
    switch (rnd() % 8) {
        case 0:
            std::snprintf(buf, sizeof buf, "%.9g", x);
            break;
        case 1:
            std::snprintf(buf, sizeof buf, "%.17g", x);
            break;
        case 2:
            std::snprintf(buf, sizeof buf, "%.6f", x);
            break;
        case 3:
            std::snprintf(buf, sizeof buf, "%.12e", x);
            break;
        case 4:
            std::snprintf(buf, sizeof buf, " %.9g\t", x);
            break;
        case 5:
            std::snprintf(buf, sizeof buf, x >= 0 ? "+%.9g" : "%.9g", x);
            break;
        case 6:
            std::snprintf(buf, sizeof buf, "%.3g", x);
            break;
        default:
            std::snprintf(buf, sizeof buf, "%.10g", x);
            break;
    }
    return buf;
}

// A BROAD-like or riftlab-like text log: random column order, unknown columns, comments and metadata, blank lines,
// CRLF, NaN gaps, repeated values.
std::string generatedText(std::mt19937& rnd, int lines) {
    std::vector<std::string> cols = {"t_s", "gyr_x", "gyr_y", "gyr_z", "acc_x", "acc_y", "acc_z"};
    if (rnd() % 2) cols = {"t_s", "gyro_x", "gyro_y", "gyro_z", "accel_x", "accel_y", "accel_z"};
    if (rnd() % 4 != 0) cols.insert(cols.end(), {"mag_x", "mag_y", "mag_z"});
    if (rnd() % 2) cols.insert(cols.end(), {"gt_qw", "gt_qx", "gt_qy", "gt_qz"});
    if (rnd() % 3 == 0) cols.insert(cols.end(), {"gt_px", "gt_py", "gt_pz"});
    for (const char* extra : {"movement", "temperature_c", "mag_valid", "host_t_s", "note", "quality"}) {
        if (rnd() % 3 == 0) cols.push_back(extra);
    }
    std::shuffle(cols.begin() + 1, cols.end(), rnd);
    const char* eol = rnd() % 4 == 0 ? "\r\n" : "\n";
    std::string s;
    if (rnd() % 2) s += std::string("# riftlab_log_version=1 mag_unit=") + (rnd() % 2 ? "uT" : "gauss") + eol;
    if (rnd() % 3 == 0) s += std::string("# recorded by a test, gt_frame=") + (rnd() % 2 ? "enu" : "world") + eol;
    for (std::size_t i = 0; i < cols.size(); ++i) s += (i ? "," : "") + cols[i];
    s += eol;
    std::normal_distribution<double> n(0.0, 3.0);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    double t = u(rnd) * 10.0;
    std::vector<std::string> prev(cols.size());
    for (int k = 0; k < lines; ++k) {
        if (rnd() % 50 == 0) s += eol;
        if (rnd() % 80 == 0) s += std::string("# mag_unit=uT note") + eol;
        t += rnd() % 10 == 0 ? 0.0 : 0.001 * (1 + rnd() % 5);
        Eigen::Quaterniond q(u(rnd), u(rnd), u(rnd), u(rnd));
        q = rnd() % 3 ? q.normalized() : Eigen::Quaterniond(q.coeffs() * (1.0 + 1e-10 * u(rnd)) / q.norm());
        const bool gap = rnd() % 20 == 0;
        for (std::size_t i = 0; i < cols.size(); ++i) {
            const std::string& c = cols[i];
            std::string f;
            if (c == "t_s")
                f = std::to_string(t);
            else if (c == "gt_qw" || c == "gt_qx" || c == "gt_qy" || c == "gt_qz") {
                const int j = c == "gt_qw" ? 3 : c == "gt_qx" ? 0 : c == "gt_qy" ? 1 : 2;
                f = gap ? "nan" : number(rnd, q.coeffs()[j]);
            } else if (c == "movement" || c == "mag_valid")
                f = rnd() % 9 == 0 ? "nan" : rnd() % 2 ? "1" : "0";
            else if (c == "note" || c == "quality")
                f = rnd() % 2 ? "free text" : "";
            else if (c.rfind("mag_", 0) == 0 && rnd() % 15 == 0)
                f = "nan";
            else if ((c == "temperature_c" || c == "host_t_s" || c.rfind("gt_p", 0) == 0) && rnd() % 10 == 0)
                f = "nan";
            else if (rnd() % 4 == 0 && !prev[i].empty())
                f = prev[i];  // sensors repeat values
            else
                f = number(rnd, rnd() % 7 == 0 ? 0.0 : n(rnd));
            prev[i] = f;
            s += (i ? "," : "") + f;
        }
        s += eol;
    }
    if (rnd() % 4 == 0) s.resize(s.size() - std::string(eol).size());  // no newline at the end
    return s;
}

// A mutation a broken file might show: cut, a byte replaced, a line moved (time backwards), a stray byte.
std::string mutated(std::mt19937& rnd, std::string s) {
    if (s.empty()) return s;
    static const char kBytes[] = {',', '\n', ' ', 'x', '0', '-', '#', '\0', 'n', 'e', '+', '.', '\r', 'i', '='};
    switch (rnd() % 4) {
        case 0:
            s.resize(rnd() % s.size());
            break;
        case 1:
            s[rnd() % s.size()] = kBytes[rnd() % sizeof kBytes];
            break;
        case 2: {
            const std::size_t a = s.find('\n', rnd() % s.size());
            if (a != std::string::npos) s.insert(rnd() % (a + 1), s.substr(a + 1, s.find('\n', a + 1) - a));
            break;
        }
        default:
            s.insert(rnd() % s.size(), 1, kBytes[rnd() % sizeof kBytes]);
            break;
    }
    return s;
}

// Both forms of the reader (records, and columns turned into records) against the reference.
void requireSame(const std::string& bytes, const std::string& name) {
    const auto now = readImuLogFromMemory(bytes, name);
    const auto before = reference::readImuLogFromMemory(bytes, name);
    INFO(bytes.substr(0, 400));
    REQUIRE(reference::firstDifference(before, now) == "");
    auto columns = readImuLogColumnsFromMemory(bytes, name);
    const Expected<ImuLog> from_columns =
        columns ? Expected<ImuLog>(toImuLog(std::move(columns.value()))) : Expected<ImuLog>(columns.error());
    REQUIRE(reference::firstDifference(before, from_columns) == "");
}

}  // namespace

TEST_CASE("generated logs read exactly as the previous reader read them", "[log]") {
    std::mt19937 rnd(20);
    int ok = 0;
    for (int k = 0; k < 300; ++k) {
        const std::string text = generatedText(rnd, 1 + static_cast<int>(rnd() % 400));
        requireSame(text, "gen.csv");
        const auto r = readImuLogFromMemory(text, "gen.csv");
        ok += r.ok() && !r->records.empty();
    }
    CHECK(ok > 250);  // the generator makes readable logs: the comparison covers values, not only errors
}

TEST_CASE("the writer's logs read exactly as before, with every value kind", "[log]") {
    std::mt19937 rnd(7);
    std::normal_distribution<double> n(0.0, 1e3);
    ImuLog log;
    for (int i = 0; i < 2000; ++i) {
        LogRecord r;
        r.sample.t_s = 1e-3 * i;
        r.sample.gyro_imu = Eigen::Vector3d(n(rnd), 1e-300 * n(rnd), -0.0);
        r.sample.accel_imu = Eigen::Vector3d(n(rnd) * 1e-12, 5e-324, n(rnd) * 1e200);
        r.sample.mag_valid = i % 7 != 0;
        r.sample.mag_imu = r.sample.mag_valid ? Eigen::Vector3d(n(rnd), n(rnd), n(rnd)) : Eigen::Vector3d::Zero();
        r.sample.temperature_c = i % 5 ? n(rnd) : std::numeric_limits<double>::quiet_NaN();
        if (i % 11) r.gt_orientation = Eigen::Quaterniond(n(rnd), n(rnd), n(rnd), n(rnd)).normalized();
        if (i % 13) r.gt_position_m = Eigen::Vector3d(n(rnd), n(rnd), n(rnd));
        r.movement = i % 3 != 0;
        log.records.push_back(r);
    }
    const std::string path = "/tmp/riftlab_log_reference_writer.csv";
    REQUIRE(writeImuLog(path, log).ok());
    std::FILE* f = std::fopen(path.c_str(), "rb");
    REQUIRE(f);
    std::string text;
    char buf[4096];
    for (std::size_t got; (got = std::fread(buf, 1, sizeof buf, f)) > 0;) text.append(buf, got);
    std::fclose(f);
    std::remove(path.c_str());
    requireSame(text, "writer.csv");
    requireSame(gzip(text), "writer.csv.gz");
    for (std::size_t cut : {text.size() - 1, text.size() - 7, text.size() / 2}) requireSame(text.substr(0, cut), "cut");
}

namespace {

// A decimal as the reader's plain-decimal path meets it or must leave it to from_chars: 1 to 20 characters, leading
// zeros, signs, a dot anywhere or none, mantissas around 2^53, exponents, and malformed ones ("1.", ".5", "1.2.3").
std::string decimalForm(std::mt19937& rnd) {
    static const char* kEdges[] = {"0",
                                   "-0",
                                   "0.0",
                                   "-0.0",
                                   "00000000000000001",
                                   "1.",
                                   ".5",
                                   "-.5",
                                   "+1.5",
                                   "1.2.3",
                                   "--1",
                                   "1-2",
                                   "-",
                                   ".",
                                   "9007199254740992",
                                   "9007199254740993",
                                   "900719925474099.3",
                                   "90071992547409.93",
                                   "0.9007199254740993",
                                   "1e5",
                                   "1.5E-3",
                                   "12345678901234567890",
                                   "0.0000000000000001",
                                   "-9.999999999999999",
                                   "1234567.8",
                                   "12345678.9",
                                   "123456789012345.6",
                                   "nan",
                                   "inf",
                                   "0x10",
                                   " 1.5",
                                   "1.5 ",
                                   "+-1"};
    if (rnd() % 8 == 0) return kEdges[rnd() % std::size(kEdges)];
    std::string s = rnd() % 2 ? "-" : "";
    if (rnd() % 4 == 0) {  // 15 or 16 digits and a dot: mantissas beyond 2^53, where one rounding must be all
        const int digits = 15 + static_cast<int>(rnd() % 2);
        const int dot = 1 + static_cast<int>(rnd() % static_cast<unsigned>(digits - 1));
        s = "9";
        for (int i = 1; i < digits; ++i)
            s += (i == dot ? "." : "") + std::string(1, static_cast<char>('0' + rnd() % 10));
        return s;
    }
    const int int_digits = 1 + static_cast<int>(rnd() % (rnd() % 4 ? 3 : 10));
    for (int i = 0; i < int_digits; ++i) s += static_cast<char>('0' + rnd() % 10);
    if (rnd() % 5 != 0) {
        s += '.';
        const int frac_digits = 1 + static_cast<int>(rnd() % (rnd() % 3 ? 12 : 18));
        for (int i = 0; i < frac_digits; ++i) s += static_cast<char>('0' + (rnd() % 3 ? rnd() % 10 : 0));
    }
    return s;
}

}  // namespace

TEST_CASE("plain decimals of every length read exactly as from_chars reads them", "[log]") {
    std::mt19937 rnd(53);
    int ok = 0;
    for (int k = 0; k < 200; ++k) {
        std::string text = "t_s,gyr_x,gyr_y,gyr_z,acc_x,acc_y,acc_z,mag_x,mag_y,mag_z\n";
        const bool malformed = k % 4 == 3;  // one file in four may hold values that are errors
        for (int line = 0; line < 300; ++line) {
            char t[32];
            std::snprintf(t, sizeof t, "%.4f", 0.001 * line);
            text += t;
            for (int i = 0; i < 9; ++i) {
                std::string f = decimalForm(rnd);
                if (!malformed) {
                    double x;
                    const char* b = f.data() + (f[0] == '+');
                    const auto r = std::from_chars(b, f.data() + f.size(), x);
                    if (f[0] == ' ' || f.back() == ' ' || r.ec != std::errc() || r.ptr != f.data() + f.size() ||
                        !std::isfinite(x))
                        f = "1.25";
                }
                text += "," + f;
            }
            text += '\n';
        }
        requireSame(text, "d.csv");
        requireSame(gzip(text), "d.csv.gz");
        ok += readImuLogFromMemory(text, "d.csv").ok();
    }
    CHECK(ok >= 150);  // the valid files read (their values compared), the others fail as before
}

TEST_CASE("mutated logs, plain and gzip, fail or read exactly as before", "[log]") {
    std::mt19937 rnd(2020);
    int errors = 0;
    for (int k = 0; k < 1000; ++k) {
        std::string text = mutated(rnd, generatedText(rnd, 1 + static_cast<int>(rnd() % 60)));
        if (rnd() % 2) text = mutated(rnd, text);
        requireSame(text, "m.csv");
        errors += !readImuLogFromMemory(text, "m.csv").ok();
    }
    CHECK(errors > 200);  // the mutations reach the error paths, whose messages are compared too
    for (int k = 0; k < 400; ++k) {
        const std::string text = generatedText(rnd, 1 + static_cast<int>(rnd() % 500));
        std::string z = gzip(text);
        switch (k % 5) {
            case 0:
                break;
            case 1:
                z.resize(rnd() % z.size());
                break;  // truncated gzip
            case 2:
                z[10 + rnd() % (z.size() - 10)] ^= 1 << (rnd() % 8);
                break;  // corrupt gzip
            case 3:
                z += gzip(generatedText(rnd, 20));
                break;  // two members
            default:
                z += "trailing bytes";
                break;
        }
        requireSame(z, "g.csv.gz");
    }
}

TEST_CASE("the parser fed in blocks of any size gives what it gives on the whole text", "[log]") {
    std::mt19937 rnd(99);
    for (int k = 0; k < 200; ++k) {
        std::string text = generatedText(rnd, 1 + static_cast<int>(rnd() % 200));
        if (k % 2) text = mutated(rnd, text);
        const auto whole = readImuLogFromMemory(text, "b.csv");
        ImuLogParser p("b.csv");
        Expected<void> fed;
        for (std::size_t pos = 0; pos < text.size() && fed.ok();) {
            const std::size_t n = std::min<std::size_t>(text.size() - pos, 1 + rnd() % (k % 3 ? 300 : 3));
            fed = p.feed(std::string_view(text).substr(pos, n));
            pos += n;
        }
        Expected<ImuLog> blocks = fed.ok() ? [&]() -> Expected<ImuLog> {
            auto c = p.finish();
            if (!c) return c.error();
            return toImuLog(std::move(c.value()));
        }()
            : Expected<ImuLog>(fed.error());
        INFO(text.substr(0, 300));
        REQUIRE(reference::firstDifference(whole, blocks) == "");
    }
}

namespace {

// A large log with only data lines (what the reader parses in two parts and joins): fixed-width times, so that a
// test can change one line's time without moving the others.
std::string cleanLargeText(std::mt19937& rnd, int lines, bool broad) {
    std::string s = broad
                        ? "t_s,gyr_x,gyr_y,gyr_z,acc_x,acc_y,acc_z,mag_x,mag_y,mag_z,gt_qw,gt_qx,gt_qy,gt_qz,movement\n"
                        : "# riftlab_log_version=1 mag_unit=gauss gt_frame=world\n" + riftlabCsvHeader() + "\n";
    std::normal_distribution<double> n(0.0, 3.0);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    char buf[64];
    auto add = [&](const std::string& f) { s += "," + f; };
    for (int k = 0; k < lines; ++k) {
        std::snprintf(buf, sizeof buf, "%012.6f", 0.0035 * k);
        s += buf;
        for (int i = 0; i < 6; ++i) add(number(rnd, n(rnd)));                                  // gyro, accel
        for (int i = 0; i < 3; ++i) add(rnd() % 9 == 0 ? "nan" : number(rnd, 20.0 * n(rnd)));  // mag
        if (!broad) {
            add(rnd() % 9 == 0 ? "nan" : number(rnd, 30.0 + n(rnd)));  // temperature
            add(rnd() % 2 ? "1" : "0");                                // mag_valid
            add(number(rnd, 100.0 + 0.0035 * k));                      // host time
        }
        const Eigen::Quaterniond q = Eigen::Quaterniond(u(rnd), u(rnd), u(rnd), u(rnd)).normalized();
        const bool gap = rnd() % 20 == 0;
        for (int j : {3, 0, 1, 2}) add(gap ? "nan" : number(rnd, q.coeffs()[j]));
        if (!broad) {
            for (int i = 0; i < 3; ++i) add(gap ? "nan" : number(rnd, n(rnd)));
        }
        add(rnd() % 2 ? "1" : "0");
        s += '\n';
    }
    return s;
}

// The reader's split (tracker/log/imu_log.cpp, feedWhole): the start of the second part's first line.
std::size_t splitOf(const std::string& text) {
    const std::size_t head = text.find('\n', std::min<std::size_t>(text.size() / 8, std::size_t{1} << 16)) + 1;
    return text.find('\n', head + (text.size() - head) / 2) + 1;
}

// The text read in two parts (threshold 0) and in one (no threshold), records and columns, against each other.
void requireSplitSame(const std::string& bytes, const std::string& name) {
    constexpr std::size_t kNever = std::numeric_limits<std::size_t>::max();
    INFO(bytes.substr(0, 300));
    const auto one = readImuLogFromMemory(bytes, name, kNever);
    REQUIRE(reference::firstDifference(one, readImuLogFromMemory(bytes, name, 0)) == "");
    auto columns = readImuLogColumnsFromMemory(bytes, name, 0);
    const Expected<ImuLog> from_columns =
        columns ? Expected<ImuLog>(toImuLog(std::move(columns.value()))) : Expected<ImuLog>(columns.error());
    REQUIRE(reference::firstDifference(one, from_columns) == "");
}

std::string withField(std::string text, std::size_t line_start, int field, const std::string& value) {
    std::size_t a = line_start;
    for (int i = 0; i < field; ++i) a = text.find(',', a) + 1;
    const std::size_t b = text.find_first_of(",\n", a);
    return text.replace(a, b - a, value);
}

std::size_t lineStart(const std::string& text, int line) {  // 1-based line number
    std::size_t p = 0;
    for (int i = 1; i < line; ++i) p = text.find('\n', p) + 1;
    return p;
}

int lineAt(const std::string& text, std::size_t pos) {
    return 1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(pos), '\n'));
}

}  // namespace

TEST_CASE("a large text parsed in two parts gives what one part gives, values and errors", "[log]") {
    std::mt19937 rnd(1212);
    for (const bool broad : {true, false}) {
        const std::string text = cleanLargeText(rnd, 40000, broad);
        REQUIRE(text.size() > 3'000'000);
        requireSplitSame(text, "s.csv");
        requireSplitSame(gzip(text), "s.csv.gz");
        const auto before = reference::readImuLogFromMemory(text, "s.csv");
        REQUIRE(reference::firstDifference(before, readImuLogFromMemory(text, "s.csv", 0)) == "");
        REQUIRE(readImuLogFromMemory(text, "s.csv", 0)->records.size() == 40000);
        // Without its last newline (the unterminated last line is read after the join).
        requireSplitSame(text.substr(0, text.size() - 1), "s.csv");

        const std::size_t split = splitOf(text);
        const int split_line = lineAt(text, split);
        REQUIRE(split_line > 15000);
        REQUIRE(split_line < 25000);
        const std::string name = broad ? "gyr_y" : "gyro_y";

        // The error of a text with `value` in column 3 of `line`, read in two parts.
        auto requireBadNumber = [&](const std::string& bad, int line, const std::string& value) {
            requireSplitSame(bad, "e.csv");
            const auto error = readImuLogFromMemory(bad, "e.csv", 0);
            REQUIRE_FALSE(error.ok());
            CHECK(error.error().message ==
                  "e.csv:" + std::to_string(line) + ": column 3 (" + name + "): '" + value + "' is not a number");
        };
        // An error in the second part: its line counts the first part's lines.
        const int late = split_line + 5000;
        const std::string bad_late = withField(text, lineStart(text, late), 2, "x");
        requireBadNumber(bad_late, late, "x");
        // Errors in both parts: the first in file order.
        const int early = split_line - 3000;
        requireBadNumber(withField(bad_late, lineStart(bad_late, early), 2, "y"), early, "y");

        // Time going back exactly at the split (each part alone is in order), and a comment in the second part.
        const std::string back = withField(text, split, 0, "00000.000001");
        REQUIRE(back.size() == text.size());
        REQUIRE(splitOf(back) == split);
        requireSplitSame(back, "e.csv");
        const auto back_error = readImuLogFromMemory(back, "e.csv", 0);
        REQUIRE_FALSE(back_error.ok());
        CHECK(back_error.error().message.rfind(
                  "e.csv:" + std::to_string(split_line) + ": column 1 (t_s): time goes backwards (00000.000001 after ",
                  0) == 0);
        std::string comment = text;
        comment.insert(lineStart(text, late), "# mag_unit=uT later\n\n");
        requireSplitSame(comment, "c.csv");
        CHECK(readImuLogFromMemory(comment, "c.csv", 0)->mag_unit == "uT");
    }
    // Generated logs of every kind (comments, blank lines, CRLF) and their mutations, split wherever they fall.
    for (int k = 0; k < 300; ++k) {
        std::string text = generatedText(rnd, 1 + static_cast<int>(rnd() % 3000));
        if (k % 2) text = mutated(rnd, text);
        requireSplitSame(text, "g.csv");
    }
}

TEST_CASE("ImuLogParser's two parts, joined, count the lines and give the samples of one part", "[log]") {
    std::mt19937 rnd(77);
    const std::string text = cleanLargeText(rnd, 3000, true);
    const std::size_t split = splitOf(text);
    ImuLogParser first("p.csv");
    REQUIRE(first.feed(std::string_view(text).substr(0, 200)).ok());
    REQUIRE_FALSE(first.readyForTail());  // a cut line is pending
    REQUIRE(first.feed(std::string_view(text).substr(200, split - 200)).ok());
    REQUIRE(first.readyForTail());
    ImuLogParser second = first.tail();
    const std::string_view tail_text = std::string_view(text).substr(split);
    REQUIRE(second.feedTail(tail_text));
    CHECK(second.lineCount() == lineAt(text, text.size()) - lineAt(text, split));
    REQUIRE(first.feedAfter(std::move(second), true, tail_text).ok());
    CHECK(first.lineCount() == 3001);
    auto joined = first.finish();
    REQUIRE(joined.ok());
    REQUIRE(reference::firstDifference(readImuLogFromMemory(text, "p.csv"),
                                       Expected<ImuLog>(toImuLog(std::move(joined.value())))) == "");
    // A comment in the tail: feedTail refuses it, and feedAfter reads the tail itself.
    ImuLogParser a("p.csv");
    REQUIRE(a.feed(std::string_view(text).substr(0, split)).ok());
    ImuLogParser b = a.tail();
    const std::string with_comment = "# gt_frame=world\n" + std::string(tail_text);
    CHECK_FALSE(b.feedTail(with_comment));
    REQUIRE(a.feedAfter(std::move(b), false, with_comment).ok());
    CHECK(a.lineCount() == 3002);
    auto read = a.finish();
    REQUIRE(read.ok());
    CHECK(read->gt_frame == GroundTruthFrame::kWorld);
    CHECK(read->size() == 3000);
}

TEST_CASE("rows written in place: the tail's rows land after the first part's, or the tail is read again", "[log]") {
    std::mt19937 rnd(31);
    const std::string text = cleanLargeText(rnd, 20000, true);
    const std::size_t split = splitOf(text);
    const int split_line = lineAt(text, split);
    const std::size_t early = lineStart(text, split_line - 2000);
    // Lines maxDataLines counts as data that are none (blank with spaces, CR alone), or does not count, in the first
    // part: the first part then ends off the tail's first row and the tail is read again.
    for (const std::string extra : {"   \n", "\r\n", "\n", "# note=1\n", "  # note=2\n"}) {
        std::string t = text;
        t.insert(early, extra);
        requireSplitSame(t, "b.csv");
    }
    // The first data line much longer than the rest: the columns reserved from it are too small for either part,
    // and both go past the capacity.
    const std::size_t first_data = text.find('\n') + 1;
    std::string long_first = text;
    long_first.insert(first_data, std::string(400, '0'));
    requireSplitSame(long_first, "l.csv");
    // The parser directly: placed, the tail started at the right row joins without reading the tail again; started
    // one row late (a gap), feedAfter reads the tail itself; both as one part.
    const std::string_view all(text);
    for (const std::size_t skew : {std::size_t{0}, std::size_t{1}}) {
        ImuLogParser first("p.csv");
        first.expectTextBytes(text.size());
        REQUIRE(first.feed(all.substr(0, early)).ok());
        REQUIRE(first.placeRows());
        const std::size_t rows = first.rows();
        ImuLogParser second = first.tail();
        second.startRow(rows + ImuLogParser::maxDataLines(all.substr(early, split - early)) + skew);
        REQUIRE(second.feedTail(all.substr(split)));
        REQUIRE(first.feed(all.substr(early, split - early)).ok());
        CHECK(first.rows() == rows + ImuLogParser::maxDataLines(all.substr(early, split - early)));
        REQUIRE(first.feedAfter(std::move(second), true, all.substr(split)).ok());
        CHECK(first.rows() == 20000);
        auto joined = first.finish();
        REQUIRE(joined.ok());
        CHECK(joined->size() == 20000);
        CHECK(joined->t_s.capacity() >= 20000);
        REQUIRE(reference::firstDifference(readImuLogFromMemory(text, "p.csv"),
                                           Expected<ImuLog>(toImuLog(std::move(joined.value())))) == "");
    }
}
