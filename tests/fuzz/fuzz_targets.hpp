// The fuzz harnesses: one function per input boundary, bytes in, 0 out, aborting (through fuzzCheck) when an
// invariant that must hold for every input is broken. libFuzzer calls them through fuzz_main.cpp; the regression
// test tests/reliability/test_fuzz_corpus.cpp calls them on every file of tests/fuzz/corpus/<target>/.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

namespace riftlab::fuzz {

// DK1 input report 1 (tracker/dk1): decode any bytes; a decoded report has finite SI values, a sample count that
// matches the valid slots, and re-decoding gives the same result.
int fuzzDk1InputReport(const std::uint8_t* data, std::size_t size);
// DK1 feature reports 2, 3, 4, 8, 9, 10 (tracker/dk1): decode any bytes as each; what decodes re-encodes (where
// an encoder exists) to bytes that decode to the same values.
int fuzzDk1FeatureReports(const std::uint8_t* data, std::size_t size);
// IMU log reader (tracker/log): riftlab CSV and BROAD, plain or gzip. The first byte picks the path (plain bytes,
// or the rest gzip-compressed in memory so the fuzzer reaches the CSV parser through zlib); a log that reads has
// finite samples with time never going backwards.
int fuzzImuLog(const std::uint8_t* data, std::size_t size);
// JSON config reader (app/config): any text; a config that parses serializes and parses back to the same text.
int fuzzConfig(const std::uint8_t* data, std::size_t size);

// Raw DK1 report files (tracker/hid/raw_log, --source raw:FILE): any text; an accepted file has in-range reports,
// writes back to text that reads back to the same reports, and decodes to finite samples in time order.
int fuzzRawReports(const std::uint8_t* data, std::size_t size);
// The command-line option parser (app/cli), one argument word per line, commands not run: the parse ends in
// success, help or a usage error with a message, never an exception; --set values give a valid config or an error.
int fuzzCli(const std::uint8_t* data, std::size_t size);

// Gzip-compresses bytes in memory as one gzip member (as the BROAD files are); empty on a zlib failure.
std::string gzipBytes(std::string_view in);

// Aborts with a message when `ok` is false: libFuzzer records the input as a crash, a unit test fails.
void fuzzCheck(bool ok, const char* what);

}  // namespace riftlab::fuzz
