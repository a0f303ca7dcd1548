// Fuzz harness of the DK1 feature report decoders 2, 3, 4, 8, 9, 10 (tracker/dk1/dk1_protocol.hpp): the same
// bytes are offered to every decoder (a host can be handed any report for any ID).
#include <cmath>
#include <span>
#include <vector>

#include "tests/fuzz/fuzz_targets.hpp"
#include "tracker/dk1/dk1_protocol.hpp"

namespace riftlab::fuzz {

namespace dk1 = tracker::dk1;

namespace {

// decode(bytes) ok => bytes carry the right ID and at least the report's size, and encode(decode(.)) is a fixed
// point: decoding the encoded report and encoding it again gives the same bytes.
template <typename Decode, typename Encode>
void checkFeature(std::span<const std::uint8_t> bytes, dk1::FeatureId id, Decode decode, Encode encode,
                  const char* what) {
    const auto r = decode(bytes);
    if (!r.ok()) {
        fuzzCheck(!r.error().message.empty(), what);
        return;
    }
    fuzzCheck(!bytes.empty() && bytes[0] == static_cast<std::uint8_t>(id), what);
    fuzzCheck(bytes.size() >= dk1::featureReportSize(id), what);
    const std::vector<std::uint8_t> once = encode(*r);
    fuzzCheck(once.size() == dk1::featureReportSize(id), what);
    const auto r2 = decode(std::span<const std::uint8_t>(once));
    fuzzCheck(r2.ok(), what);
    fuzzCheck(encode(*r2) == once, what);
}

}  // namespace

int fuzzDk1FeatureReports(const std::uint8_t* data, std::size_t size) {
    const std::span<const std::uint8_t> b(data, size);
    (void)dk1::featureCommandId(b);
    checkFeature(b, dk1::FeatureId::kConfig, dk1::decodeConfig, dk1::encodeConfig, "config report (2)");
    checkFeature(b, dk1::FeatureId::kCalibrate, dk1::decodeCalibration, dk1::encodeCalibration,
                 "calibration report (3)");
    checkFeature(b, dk1::FeatureId::kRange, dk1::decodeRange, dk1::encodeRange, "range report (4)");
    checkFeature(b, dk1::FeatureId::kKeepAlive, dk1::decodeKeepAlive, dk1::encodeKeepAlive, "keep-alive report (8)");
    checkFeature(b, dk1::FeatureId::kDisplayInfo, dk1::decodeDisplayInfo, dk1::encodeDisplayInfo,
                 "display info report (9)");
    checkFeature(b, dk1::FeatureId::kSerial, dk1::decodeSerial, dk1::encodeSerial, "serial report (10)");

    if (const auto cal = dk1::decodeCalibration(b)) {
        fuzzCheck(cal->accelScale().allFinite() && cal->gyroScale().allFinite(), "calibration matrix not finite");
    }
    if (const auto cfg = dk1::decodeConfig(b)) {
        fuzzCheck(std::isfinite(cfg->reportRateHz()) && cfg->reportRateHz() > 0, "report rate not finite");
    }
    if (const auto disp = dk1::decodeDisplayInfo(b)) {
        // The optics the renderer uses: whatever the device sends, they must be finite (or the decoder refuses it).
        const dk1::DerivedOptics o = dk1::deriveOptics(*disp);
        bool finite = std::isfinite(o.h_screen_size_m) && std::isfinite(o.v_screen_size_m) &&
                      std::isfinite(o.v_center_m) && std::isfinite(o.lens_separation_m) &&
                      std::isfinite(o.eye_to_screen_m) && std::isfinite(o.lens_center_offset) &&
                      std::isfinite(o.fov_y_deg);
        for (double k : o.distortion_k) finite = finite && std::isfinite(k);
        fuzzCheck(finite, "display info decodes to non-finite optics");
    }
    return 0;
}

}  // namespace riftlab::fuzz
