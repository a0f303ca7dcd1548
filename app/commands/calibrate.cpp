#include "app/commands/calibrate.hpp"

#include <chrono>
#include <cstdio>
#include <iostream>
#include <limits>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "app/common/exit_codes.hpp"
#include "app/common/progress.hpp"
#include "app/config/config.hpp"
#include "app/sources/replay_source.hpp"
#include "app/sources/source_factory.hpp"
#include "app/ui/mag_wizard.hpp"

namespace riftlab::app {

int runCalibrate(const CalibrateOptions& o) {
    const bool explicit_config = !o.config_path.empty();
    const std::string config_path = explicit_config ? o.config_path : defaultConfigPath();
    // The file may not exist yet: calibrate creates it.
    Expected<AppConfig> config = loadConfig(config_path, true);
    if (!config) {
        std::cerr << "riftlab calibrate: " << config.error().message << "\n";
        return kExitUsage;
    }
    Expected<SourceSpec> spec = parseSourceSpec(o.log.empty() ? o.source : "replay:" + o.log);
    if (!spec) {
        std::cerr << "riftlab calibrate: " << spec.error().message << "\n";
        return kExitUsage;
    }
    SourceOptions source_options;
    source_options.default_scenario = "look_around";
    source_options.seed = o.seed;
    source_options.sim_seconds = o.seconds;
    Expected<OpenedSource> opened = openSource(*spec, source_options);
    if (!opened) {
        std::cerr << "riftlab calibrate: " << opened.error().message << "\n";
        return opened.error().code == ErrorCode::kInvalidArgument ? kExitUsage : kExitFailure;  // e.g. no such scenario
    }
    SampleSource& source = *opened->source;
    std::cout << opened->first_line << "\n";
    if (source.live()) {
        std::cout << "turn the headset slowly through every direction: look up, down, all around, tilt it left and "
                     "right, until the coverage is full\n";
    }

    // A log says its magnetometer unit (BROAD: uT); the config stores gauss, the DK1's unit (1 gauss = 100 uT).
    // The wizard keeps at most kMaxSamples: a long log is thinned evenly so the fit sees all of it.
    double to_gauss = 1.0;
    std::size_t stride = 1;
    std::string unit_note;
    if (const auto* replay = dynamic_cast<const ReplaySource*>(&source)) {
        const std::string& unit = replay->log().mag_unit;
        if (unit == "uT") {
            to_gauss = 0.01;
            unit_note = " (the log's magnetometer is in uT, converted to gauss)";
        } else if (unit != "gauss") {
            std::cerr << "riftlab calibrate: " << o.log << ": unknown mag_unit '" << unit << "' (gauss or uT)\n";
            return kExitFailure;
        }
        std::size_t with_mag = 0;
        for (const auto& r : replay->log().records) with_mag += r.sample.mag_valid ? 1 : 0;
        stride = with_mag / ui::MagWizard::kMaxSamples + 1;
    }
    const double limit_s = (!o.log.empty() && !o.seconds_given) ? std::numeric_limits<double>::infinity() : o.seconds;

    ui::MagWizard wizard;
    wizard.start();
    std::size_t mag_seen = 0;
    std::vector<tracker::ImuSample> buffer;
    ProgressOptions progress_options;
    progress_options.quiet = o.quiet;
    progress_options.unit = "% of directions";
    Progress progress("calibrate", 100, progress_options);
    const auto wall0 = std::chrono::steady_clock::now();
    const double step_s = 0.1;
    double t = 0.0;
    // Live sources deliver in real time; logs and the simulated head are stepped as fast as they go.
    while (t < limit_s && !source.finished()) {
        t += step_s;
        if (source.live()) {
            std::this_thread::sleep_until(wall0 + std::chrono::duration<double>(t));
        }
        buffer.clear();
        source.read(t, buffer);
        for (const tracker::ImuSample& s : buffer) {
            if (s.mag_valid && mag_seen++ % stride == 0) wizard.addSample(s.mag_imu * to_gauss);
        }
        progress.set(static_cast<std::int64_t>(100.0 * wizard.coverage()));
        // Stop early once the sphere is covered (live: no need to keep turning).
        if (source.live() && wizard.coverage() >= 0.95 && wizard.samples() >= 4 * ui::MagWizard::kMinSamples) break;
    }
    progress.finish();
    std::printf("collected %zu magnetometer samples (of %zu) over %.1f s, coverage %.0f%% of the directions%s\n",
                wizard.samples(), mag_seen, t, 100.0 * wizard.coverage(), unit_note.c_str());
    if (const auto why = wizard.fit()) {
        std::cerr << "riftlab calibrate: no calibration: " << *why << "\n";
        return kExitFailure;
    }
    const ui::MagFitResult& r = *wizard.result();
    std::printf("hard iron offset: %.5f %.5f %.5f\n", r.offset.x(), r.offset.y(), r.offset.z());
    std::printf("soft iron matrix: [%.5f %.5f %.5f; %.5f %.5f %.5f; %.5f %.5f %.5f]\n", r.matrix(0, 0), r.matrix(0, 1),
                r.matrix(0, 2), r.matrix(1, 0), r.matrix(1, 1), r.matrix(1, 2), r.matrix(2, 0), r.matrix(2, 1),
                r.matrix(2, 2));
    std::printf("field %.4f, RMS residual %.5f (%.2f%% of the field)\n", r.field_norm, r.residual,
                100.0 * r.relative_residual);
    if (r.relative_residual > 0.1) {
        std::cout << "warning: the residual is above 10 %: magnetic disturbances nearby, or the headset was moved "
                     "through a changing field; consider calibrating again elsewhere\n";
    }
    if (o.dry_run) {
        std::cout << "dry run: the configuration was not changed\n";
        return kExitOk;
    }
    AppConfig updated = *config;
    wizard.accept(updated);
    if (auto ok = validateConfig(updated); !ok) {
        std::cerr << "riftlab calibrate: the fit is outside what a config may hold, not saved: " << ok.error().message
                  << "\n";
        return kExitFailure;
    }
    if (auto ok = saveConfig(config_path, updated); !ok) {
        std::cerr << "riftlab calibrate: " << ok.error().message << "\n";
        return kExitFailure;
    }
    std::cout << "saved the calibration (mag_calibration.*) to " << config_path << "\n";
    return kExitOk;
}

}  // namespace riftlab::app
