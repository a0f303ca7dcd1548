// Accuracy on the 14 BROAD trials with default parameters (issue 17 acceptance): 9D mean total RMSE <= 2.30 deg,
// 9D mean inclination <= 0.73 deg, 6D mean inclination <= 0.73 deg; and a disturbed magnetometer never makes the
// estimate worse than the magnetometer off.
#include <algorithm>
#include <catch2/catch.hpp>
#include <filesystem>

#include "tracker/eval/orientation_eval.hpp"
#include "tracker/fusion/fusion.hpp"
#include "tracker/log/log_reader.hpp"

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
        {5000, {0.71107575160223058, -0.70210010408190748, -0.025010051298683996, -0.028305770887479997}},
        {10000, {0.71112557790800812, -0.70201105416367626, -0.025433482457670957, -0.028879581837018362}},
        {15000, {-0.23851438299446767, -0.84546017675928731, -0.0062358528828342866, -0.47777514874441357}},
        {20000, {-0.95024151287159575, 0.20843116210555043, -0.20650658032934627, -0.10465443210638502}},
        {25000, {0.49155740147477794, -0.13153376071249567, 0.75515304621699797, 0.41329658556220877}},
        {30000, {0.65646940307374668, -0.36956330301522206, -0.62860379048605641, -0.19320497529577096}},
        {35000, {-0.58375029715650573, 0.52538675093706177, 0.51920530319798397, 0.33709079732407199}},
        {40000, {0.71205112790127567, -0.70122024635572744, -0.024222793411751573, -0.026203313429131521}},
        {45000, {0.71249535580062595, -0.70071744413691583, -0.025089212047612247, -0.026757482758987542}},
        {48279, {0.71234209018295158, -0.70090591626904264, -0.024606356412296106, -0.026347112117812495}},
    };
    const std::vector<Checkpoint> expected6 = {
        {5000, {0.71149873257772311, -0.70261993028699532, -0.0048775433648542282, -0.0084259524396686474}},
        {10000, {0.71156354550531098, -0.70255240084305959, -0.0048754074122315631, -0.008583424731926385}},
        {15000, {-0.23837247042713608, -0.85352469838021039, -0.010322895448551347, -0.46321441301733418}},
        {20000, {-0.9465625654518427, 0.20660684718699884, -0.2227626768646582, -0.10821141426285033}},
        {25000, {0.4785424389398269, -0.12443084519374237, 0.76346704987579117, 0.41549026781845194}},
        {30000, {0.64615255418433437, -0.36637002146203662, -0.63920400602087157, -0.19919368158111211}},
        {35000, {-0.56621402520536235, 0.51392082562341124, 0.53827536501717221, 0.35432568925625818}},
        {40000, {0.7104407998444694, -0.69953739158114348, -0.05364118779749516, -0.055171828571058512}},
        {45000, {0.71092006291224763, -0.69908481567291303, -0.053588837527300884, -0.054784314697621024}},
        {48279, {0.71075615345544263, -0.69925874495157392, -0.053501553424560117, -0.054776653011404032}},
    };
    const Eigen::Vector3d bias9(-0.00056750757818076832, 0.00088798823060281119, -0.0020741299303198291);
    const Eigen::Vector3d bias6(-0.00056750738619166998, 0.00088798941872677791, -0.0020741299843411855);
    FusionParams p9;
    FusionParams p6;
    p6.mag_enabled = false;
    checkCheckpoints(samples, p9, expected9, bias9);
    checkCheckpoints(samples, p6, expected6, bias6);
}
