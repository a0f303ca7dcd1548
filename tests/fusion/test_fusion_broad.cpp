// Accuracy on the 14 BROAD trials with default parameters (issue 17 acceptance): 9D mean total RMSE <= 2.30 deg,
// 9D mean inclination <= 0.73 deg, 6D mean inclination <= 0.73 deg; and a disturbed magnetometer never makes the
// estimate worse than the magnetometer off.
#include <algorithm>
#include <catch2/catch.hpp>
#include <filesystem>

#include "tracker/eval/orientation_eval.hpp"
#include "tracker/fusion/fusion.hpp"
#include "tracker/log/imu_log.hpp"

using namespace riftlab::tracker;

TEST_CASE("BROAD accuracy with default parameters meets the issue's bounds", "[fusion][broad]") {
    std::vector<std::string> files;
    for (const auto& e : std::filesystem::directory_iterator(RIFTLAB_BROAD_DIR)) {
        if (e.path().string().ends_with(".csv.gz")) files.push_back(e.path().string());
    }
    std::sort(files.begin(), files.end());
    REQUIRE(files.size() == 14);
    std::vector<eval::OrientationErrors> e9, e6;
    FusionParams p9;
    FusionParams p6;
    p6.mag_enabled = false;
    for (const std::string& f : files) {
        auto log = log::readImuLog(f);
        REQUIRE(log.ok());
        e9.push_back(eval::runOrientationEval(log->records, p9).errors);
        e6.push_back(eval::runOrientationEval(log->records, p6).errors);
        INFO(log->name << ": 9D total " << e9.back().total_deg << " (heading offset removed "
                       << e9.back().total_heading_aligned_deg << "), 6D total " << e6.back().total_deg
                       << " (heading offset removed " << e6.back().total_heading_aligned_deg << "), 6D incl "
                       << e6.back().inclination_deg);
        CHECK(e9.back().samples > 10000);
        if (log->name.find("_disturbed_") != std::string::npos) {
            // Every disturbed trial: the heading's shape (its constant offset removed, the only fair comparison
            // with a 6D filter whose heading is arbitrary) is never worse with the magnetometer.
            CHECK(e9.back().total_heading_aligned_deg <= e6.back().total_heading_aligned_deg);
        }
        if (log->name.find("magnet") != std::string::npos) {
            // The magnet trials: also the plain total, against a 6D filter that starts at the right heading.
            // (Trial 27, the vibrating phone, is left out of this one: its magnetometer's north is 4.5 deg off the
            // reference's north already at rest before the movement, which no filter can see; docs/orientation.md.)
            CHECK(e9.back().total_deg <= e6.back().total_deg);
        }
    }
    const auto m9 = eval::meanErrors(e9);
    const auto m6 = eval::meanErrors(e6);
    INFO("9D total " << m9.total_deg << ", 9D inclination " << m9.inclination_deg << ", 6D inclination "
                     << m6.inclination_deg);
    CHECK(m9.total_deg <= 2.30);
    CHECK(m9.inclination_deg <= 0.73);
    CHECK(m6.inclination_deg <= 0.73);
}

namespace {

struct Checkpoint {
    long sample;  // samples processed (1-based)
    double q[4];  // w, x, y, z of worldFromImu() after it
};

// The estimate at the checkpoints against the recorded one, to 1e-12 (sign of q ignored).
void checkCheckpoints(const std::vector<ImuSample>& samples, const FusionParams& p,
                      const std::vector<Checkpoint>& expected, const Eigen::Vector3d& bias) {
    Fusion f(p);
    std::size_t next = 0;
    double worst = 0.0;
    for (std::size_t i = 0; i < samples.size(); ++i) {
        f.update(samples[i]);
        if (next < expected.size() && static_cast<long>(i + 1) == expected[next].sample) {
            const Eigen::Quaterniond q = f.worldFromImu();
            const Eigen::Vector4d e(expected[next].q[1], expected[next].q[2], expected[next].q[3], expected[next].q[0]);
            const double d = std::min((q.coeffs() - e).cwiseAbs().maxCoeff(), (q.coeffs() + e).cwiseAbs().maxCoeff());
            worst = std::max(worst, d);
            ++next;
        }
    }
    INFO("largest difference " << worst);
    CHECK(next == expected.size());
    CHECK(worst <= 1e-12);
    CHECK((f.state().gyro_bias_imu - bias).cwiseAbs().maxCoeff() <= 1e-12);
}

}  // namespace

// The filter's output over a whole BROAD trial (magnet attached: the yaw step's disturbance, hysteresis and
// re-finding paths all run) equals the one recorded with issue 26's filter to 1e-12, 9D and 6D:
// a cheaper update must not change the estimate. Regenerate the figures only for an intended change of the filter.
TEST_CASE("BROAD estimate equals the recorded one to 1e-12", "[fusion][broad]") {
    auto log = log::readImuLog(std::string(RIFTLAB_BROAD_DIR) + "/33_disturbed_attached_magnet_2cm.csv.gz");
    REQUIRE(log.ok());
    std::vector<ImuSample> samples;
    for (const auto& r : log->records) samples.push_back(r.sample);
    REQUIRE(samples.size() == 48279);
    const std::vector<Checkpoint> expected9 = {
        {5000, {0.71107055930175322, -0.70210262775035448, -0.025045729653345256, -0.028342039913709902}},
        {10000, {0.71112495139793452, -0.70201054693245857, -0.02544869412980167, -0.028893934691615608}},
        {15000, {-0.23851506429586788, -0.845449909913496, -0.0062310248231386639, -0.47779303915068999}},
        {20000, {-0.95024730961570292, 0.20843196145198467, -0.20648209422436445, -0.1046485201907668}},
        {25000, {0.4915809109913063, -0.13154040942025044, 0.75513957786409214, 0.41329111602083946}},
        {30000, {0.65648042889204439, -0.36955998411048246, -0.62859651251724658, -0.19319753900382053}},
        {35000, {-0.58375779223653856, 0.52538317345109242, 0.51920492687229081, 0.33708397317155353}},
        {40000, {0.71205564663826615, -0.70121619044905892, -0.024226987940466002, -0.02618517515698875}},
        {45000, {0.71249542732816107, -0.70071763485503324, -0.02508575606681071, -0.026753823692815183}},
        {48279, {0.71234309504964566, -0.70090508895452985, -0.024602269054117779, -0.026345769491945583}},
    };
    const std::vector<Checkpoint> expected6 = {
        {5000, {0.71149504894439952, -0.70262435628856823, -0.0048398796233923109, -0.0083895675045019529}},
        {10000, {0.71156373145116525, -0.70255296396102362, -0.0048361763143641217, -0.0085440219762776878}},
        {15000, {-0.2383725121141079, -0.85354713127921911, -0.010334749060305346, -0.46317278969655146}},
        {20000, {-0.94655320259914622, 0.206600180528167, -0.22280448676198844, -0.10821996458027239}},
        {25000, {0.47851278586761631, -0.12440853149104573, 0.76348745102507876, 0.41549361388676237}},
        {30000, {0.64618124547374323, -0.36637241032601359, -0.63917910406731782, -0.19917612274971558}},
        {35000, {-0.56624287151118957, 0.51393164343703923, 0.53825266052084464, 0.35429839087850606}},
        {40000, {0.71044709168185771, -0.69953599808559019, -0.053620152631342961, -0.055128908341979081}},
        {45000, {0.71092191976101637, -0.69908683387476733, -0.053563542863684532, -0.054759196324952415}},
        {48279, {0.71075911855280738, -0.69925981016404692, -0.053473658015015947, -0.054751814416241613}},
    };
    const Eigen::Vector3d bias9(-0.00056861575196595941, 0.0008860523126813112, -0.0020740937950984085);
    const Eigen::Vector3d bias6(-0.00056861575193831052, 0.00088605231279754028, -0.0020740937950986808);
    FusionParams p9;
    FusionParams p6;
    p6.mag_enabled = false;
    checkCheckpoints(samples, p9, expected9, bias9);
    checkCheckpoints(samples, p6, expected6, bias6);
}
