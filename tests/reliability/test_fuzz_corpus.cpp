// The fuzz corpus as regression tests: every file of tests/fuzz/corpus/<target>/ (the seeds, and every input that
// ever crashed a target, named crash-*) goes through that target's harness, which aborts on any broken invariant;
// under the ASan/UBSan CI stage this also checks memory safety. Each seed is then mutated a few hundred times with
// a fixed seed (bit flips, cuts, inserted bytes), a small deterministic fuzz run inside the unit suite.
#include <catch2/catch.hpp>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "tests/fuzz/fuzz_targets.hpp"

namespace {

namespace fs = std::filesystem;
using Harness = int (*)(const std::uint8_t*, std::size_t);

std::vector<std::string> corpus(const std::string& target) {
    std::vector<std::string> files;
    const fs::path dir = fs::path(RIFTLAB_FUZZ_CORPUS_DIR) / target;
    if (!fs::is_directory(dir)) return files;
    for (const auto& e : fs::directory_iterator(dir)) {
        if (!e.is_regular_file()) continue;
        std::ifstream in(e.path(), std::ios::binary);
        files.emplace_back(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    }
    return files;
}

void run(Harness h, const std::string& bytes) { h(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size()); }

// xorshift64*: a fixed, platform-independent sequence.
struct Rng {
    std::uint64_t s;
    std::uint64_t next() {
        s ^= s >> 12;
        s ^= s << 25;
        s ^= s >> 27;
        return s * 2685821657736338717ull;
    }
    std::size_t below(std::size_t n) { return n ? static_cast<std::size_t>(next() % n) : 0; }
};

std::string mutate(const std::string& in, Rng& rng) {
    std::string s = in;
    const int edits = 1 + static_cast<int>(rng.below(4));
    for (int e = 0; e < edits; ++e) {
        switch (rng.below(5)) {
            case 0:  // flip a bit
                if (!s.empty()) s[rng.below(s.size())] ^= static_cast<char>(1u << rng.below(8));
                break;
            case 1:  // cut the end
                s.resize(rng.below(s.size() + 1));
                break;
            case 2:  // insert a byte
                s.insert(s.begin() + static_cast<std::ptrdiff_t>(rng.below(s.size() + 1)),
                         static_cast<char>(rng.next() & 0xff));
                break;
            case 3:  // replace a byte with an interesting one
                if (!s.empty()) {
                    const char interesting[] = {0, '\n', ',', '-', '.', 'e', 'n', '9', '"', '\x7f', '\xff'};
                    s[rng.below(s.size())] = interesting[rng.below(sizeof interesting)];
                }
                break;
            default:  // duplicate a chunk
                if (!s.empty()) {
                    const std::size_t a = rng.below(s.size());
                    const std::size_t n = rng.below(std::min<std::size_t>(64, s.size() - a) + 1);
                    s.insert(rng.below(s.size() + 1), s.substr(a, n));
                }
                break;
        }
    }
    return s;
}

void replay(const std::string& target, Harness h, int mutants_per_seed) {
    const std::vector<std::string> files = corpus(target);
    INFO("corpus " << RIFTLAB_FUZZ_CORPUS_DIR << "/" << target);
    REQUIRE(files.size() >= 3);  // the seeds are in the tree
    for (const std::string& f : files) run(h, f);
    Rng rng{0x9e3779b97f4a7c15ull};
    for (const std::string& f : files) {
        for (int i = 0; i < mutants_per_seed; ++i) run(h, mutate(f, rng));
    }
    SUCCEED(files.size() << " corpus files and " << files.size() * mutants_per_seed << " mutants");
}

}  // namespace

TEST_CASE("fuzz corpus: IMU log reader", "[reliability][fuzz]") {
    replay("fuzz_imu_log", riftlab::fuzz::fuzzImuLog, 200);
}

TEST_CASE("fuzz corpus: config reader", "[reliability][fuzz]") {
    replay("fuzz_config", riftlab::fuzz::fuzzConfig, 200);
}

TEST_CASE("fuzz corpus: DK1 input report decoder", "[reliability][fuzz]") {
    replay("fuzz_dk1_input_report", riftlab::fuzz::fuzzDk1InputReport, 300);
}

TEST_CASE("fuzz corpus: DK1 feature report decoders", "[reliability][fuzz]") {
    replay("fuzz_dk1_feature_reports", riftlab::fuzz::fuzzDk1FeatureReports, 300);
}

TEST_CASE("fuzz corpus: raw report file reader", "[reliability][fuzz]") {
    replay("fuzz_raw_reports", riftlab::fuzz::fuzzRawReports, 200);
}

TEST_CASE("fuzz corpus: command-line option parser", "[reliability][fuzz]") {
    replay("fuzz_cli", riftlab::fuzz::fuzzCli, 100);
}
