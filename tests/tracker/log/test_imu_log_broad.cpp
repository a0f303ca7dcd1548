// riftlab_log on the BROAD files: every trial reads, with the sample and movement counts of trials_index.csv, and
// exactly as the previous reader (tests/tracker/log/reference_imu_log.cpp) read it.
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "tests/tracker/log/reference_imu_log.hpp"
#include "tracker/log/log_reader.hpp"

using namespace riftlab::tracker::log;

TEST_CASE("all BROAD trials read with the counts of trials_index.csv", "[log][broad]") {
    const std::string dir = RIFTLAB_BROAD_DIR;
    std::ifstream index(dir + "/trials_index.csv");
    REQUIRE(index.good());
    std::string line;
    std::getline(index, line);  // header
    int files = 0;
    while (std::getline(index, line)) {
        std::vector<std::string> f;
        std::stringstream ss(line);
        std::string cell;
        while (std::getline(ss, cell, ',') && f.size() < 9) f.push_back(cell);
        REQUIRE(f.size() >= 9);
        const std::string& file = f[1];
        const long n_samples = std::stol(f[4]);
        const long movement = std::stol(f[6]);
        const long nan_in_movement = std::stol(f[8]);
        INFO(file);
        auto log = readImuLog(dir + "/" + file);
        REQUIRE(log.ok());
        CHECK(log->mag_unit == "uT");
        CHECK(log->gt_frame == GroundTruthFrame::kEnu);
        CHECK(static_cast<long>(log->records.size()) == n_samples);
        long mov = 0, mov_nan = 0;
        for (const LogRecord& r : log->records) {
            mov += r.movement;
            mov_nan += r.movement && !r.gt_orientation;
        }
        CHECK(mov == movement);
        CHECK(mov_nan == nan_in_movement);
        ++files;
    }
    CHECK(files == 14);
}

TEST_CASE("every BROAD trial reads exactly as the previous reader read it", "[log][broad]") {
    const std::string dir = RIFTLAB_BROAD_DIR;
    int files = 0;
    for (const auto& e : std::filesystem::directory_iterator(dir)) {
        const std::string path = e.path().string();
        if (!path.ends_with(".csv.gz")) continue;
        INFO(path);
        std::ifstream in(path, std::ios::binary);
        std::stringstream bytes;
        bytes << in.rdbuf();
        const std::string gz = bytes.str();
        const auto before = reference::readImuLogFromMemory(gz, path);
        REQUIRE(before.ok());
        CHECK(reference::firstDifference(before, readImuLog(path)) == "");
        CHECK(reference::firstDifference(before, readImuLogFromMemory(gz, path)) == "");
        auto columns = readImuLogColumns(path);
        REQUIRE(columns.ok());
        CHECK(reference::firstDifference(before, toImuLog(std::move(columns.value()))) == "");
        ++files;
    }
    CHECK(files == 14);
}
