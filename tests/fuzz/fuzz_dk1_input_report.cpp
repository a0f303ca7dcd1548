// Fuzz harness of the DK1 input report 1 decoder (tracker/dk1/dk1_protocol.hpp).
#include <cmath>
#include <span>

#include "tests/fuzz/fuzz_targets.hpp"
#include "tracker/dk1/dk1_protocol.hpp"

namespace riftlab::fuzz {

namespace dk1 = tracker::dk1;

namespace {

bool sameReport(const dk1::SensorReport& a, const dk1::SensorReport& b) {
    if (a.sample_count != b.sample_count || a.timestamp_ms != b.timestamp_ms ||
        a.last_command_id != b.last_command_id || a.temperature_centi_c != b.temperature_centi_c ||
        a.mag_fields != b.mag_fields) {
        return false;
    }
    for (int i = 0; i < 3; ++i) {
        if (a.slots[i].accel != b.slots[i].accel || a.slots[i].gyro != b.slots[i].gyro) return false;
    }
    return true;
}

}  // namespace

int fuzzDk1InputReport(const std::uint8_t* data, std::size_t size) {
    const std::span<const std::uint8_t> bytes(data, size);
    const dk1::DecodeResult r = dk1::decodeSensorReport(bytes);
    fuzzCheck(dk1::describe(r.error) != nullptr, "describe() of a decode error is null");

    // Any 62 to 64 bytes starting with report ID 1 are a report (every bit pattern is a valid sample).
    const bool well_formed =
        size >= dk1::kSensorReportSize && size <= dk1::kSensorReportMaxSize && data[0] == dk1::kSensorReportId;
    fuzzCheck(r.report.has_value() == well_formed, "decoder accepts a malformed or rejects a well-formed report");
    if (!r.report) {
        if (size == 0) fuzzCheck(r.error == dk1::DecodeError::kEmpty, "zero bytes not reported as empty");
        return 0;
    }

    const dk1::SensorReport& rep = *r.report;
    const int valid = rep.validSlots();
    fuzzCheck(valid >= 0 && valid <= 3 && valid == std::min<int>(rep.sample_count, 3), "bad valid slot count");
    // 21-bit counts of 1e-4 SI: |value| <= 2^20 * 1e-4 on every axis; 16-bit mag counts <= 3.2768 gauss.
    const double kMaxSi = 1048576 * 1e-4 + 1e-9;
    for (int i = 0; i < valid; ++i) {
        fuzzCheck(rep.slotSpanMs(i) >= 1 && rep.slotSpanMs(i) <= 253, "slot span out of range");
        const Eigen::Vector3d a = rep.accel(i), g = rep.gyro(i);
        fuzzCheck(a.allFinite() && g.allFinite(), "decoded sample is not finite");
        fuzzCheck(a.cwiseAbs().maxCoeff() <= kMaxSi && g.cwiseAbs().maxCoeff() <= kMaxSi,
                  "decoded sample outside the 21-bit range");
    }
    fuzzCheck(rep.mag().allFinite() && rep.mag().cwiseAbs().maxCoeff() <= 3.2768 + 1e-9, "decoded mag out of range");
    fuzzCheck(std::isfinite(rep.temperatureC()), "temperature not finite");

    // Encode (as the firmware would) and decode again: the same report.
    const auto again_bytes = dk1::encodeSensorReport(rep);
    const dk1::DecodeResult again = dk1::decodeSensorReport(again_bytes);
    fuzzCheck(again.report.has_value(), "an encoded report does not decode");
    fuzzCheck(sameReport(rep, *again.report), "a report does not survive encode + decode");
    return 0;
}

}  // namespace riftlab::fuzz
