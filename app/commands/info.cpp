// riftlab info: what the DK1 reports (USB strings, serial, ranges, config, keep-alive, display info, factory
// calibration) and the optics derived from it, after riftlab's open sequence, then the monitors and which one the
// demo takes for the Rift's panel. --source emulator shows the emulator. First of all the DK1's hidraw node(s) and
// whether this user can open them (app/sources/dk1_access.hpp): permission denied (the udev step), busy, or no DK1 at
// all.
#include "app/commands/info.hpp"

#include <algorithm>
#include <cstdio>
#include <iostream>
#include <sstream>

#include "app/common/exit_codes.hpp"
#include "app/platform/window.hpp"
#include "app/sources/device_source.hpp"
#include "app/sources/dk1_access.hpp"
#include "tracker/hid/hid_api_real.hpp"

namespace riftlab::app {

namespace {

std::string flagNames(std::uint8_t f) {
    using namespace tracker::dk1::config_flags;
    std::string s;
    auto add = [&](std::uint8_t bit, const char* name) {
        if (f & bit) s += std::string(s.empty() ? "" : " ") + name;
    };
    add(kRawMode, "RawMode");
    add(kCalibrationTest, "CalibrationTest");
    add(kUseCalibration, "UseCalibration");
    add(kAutoCalibration, "AutoCalibration");
    add(kMotionKeepAlive, "MotionKeepAlive");
    add(kCommandKeepAlive, "CommandKeepAlive");
    add(kSensorCoordinates, "SensorCoordinates");
    return s.empty() ? "none" : s;
}

void printInfo(const tracker::hid::DeviceInfo& i, const tracker::hid::DeviceParams& p) {
    char line[512];
    std::printf("backend:            %s\n", i.backend.c_str());
    std::printf("path:               %s\n", i.path.c_str());
    std::printf("manufacturer:       %s\n", i.manufacturer.c_str());
    std::printf("product:            %s (release 0x%04x)\n", i.product.c_str(), i.release);
    std::printf("serial:             %s (USB string: %s)\n", i.serial.c_str(), i.usb_serial.c_str());
    std::printf("range:              accel +-%d g, gyro +-%d deg/s, mag +-%.2f gauss\n", i.range.accel_range_g,
                i.range.gyro_range_deg_s, i.range.mag_range_mgauss * 1e-3);
    std::printf("config:             flags 0x%02x (%s), %s coordinates\n", i.config.flags,
                flagNames(i.config.flags).c_str(), i.hmd_mode ? "HMD" : "sensor (remapped on the host)");
    std::printf("reports:            interval %d -> %.0f Hz, IMU sample rate %d Hz\n", i.config.packet_interval,
                i.config.reportRateHz(), i.config.sample_rate_hz);
    std::printf("keep-alive:         %d ms, re-sent every %.1f s\n", i.keepalive.interval_ms, p.keepalive_period_s);
    const auto& d = i.display;
    std::snprintf(line, sizeof line,
                  "display:            type %d (%s), %d x %d px, %.2f x %.2f mm, v centre %.2f mm, lens separation "
                  "%.2f mm, eye to screen %.2f / %.2f mm\n",
                  d.distortion_type,
                  (d.distortion_type & 0x0F) == 0   ? "none"
                  : (d.distortion_type & 0x0F) == 1 ? "screen only"
                                                    : "with distortion",
                  d.h_resolution, d.v_resolution, d.h_screen_size_um * 1e-3, d.v_screen_size_um * 1e-3,
                  d.v_center_um * 1e-3, d.lens_separation_um * 1e-3, d.eye_to_screen_left_um * 1e-3,
                  d.eye_to_screen_right_um * 1e-3);
    std::fputs(line, stdout);
    std::printf("display K:          %g %g %g %g %g %g\n", d.distortion_k[0], d.distortion_k[1], d.distortion_k[2],
                d.distortion_k[3], d.distortion_k[4], d.distortion_k[5]);
    const auto& o = i.optics;
    std::printf(
        "optics (SDK 0.2.x): eye to screen %.4f m, K {%g, %g, %g, %g}%s, lens centre offset %.5f, distortion "
        "scale %.4f, vertical FOV %.1f deg\n",
        o.eye_to_screen_m, o.distortion_k[0], o.distortion_k[1], o.distortion_k[2], o.distortion_k[3],
        o.uses_report_distortion ? " (from the report)" : " (SDK constants: type 1 ignores the report's)",
        o.lens_center_offset, o.distortion_scale, o.fov_y_deg);
    if (i.calibration) {
        const auto& c = *i.calibration;
        std::printf(
            "calibration:        accel offset (%.4f, %.4f, %.4f) m/s^2, gyro offset (%.4f, %.4f, %.4f) rad/s, "
            "at %.2f C (applied by the firmware)\n",
            c.accel_offset[0] * 1e-4, c.accel_offset[1] * 1e-4, c.accel_offset[2] * 1e-4, c.gyro_offset[0] * 1e-4,
            c.gyro_offset[1] * 1e-4, c.gyro_offset[2] * 1e-4, c.temperature_centi_c * 0.01);
        std::ostringstream a, g;
        a << c.accelScale().format(Eigen::IOFormat(5, 0, " ", "; ", "", "", "[", "]"));
        g << c.gyroScale().format(Eigen::IOFormat(5, 0, " ", "; ", "", "", "[", "]"));
        std::printf("calibration scale:  accel %s, gyro %s\n", a.str().c_str(), g.str().c_str());
    } else {
        std::printf("calibration:        (report 3 not readable)\n");
    }
}

// The monitors (GLFW's list) and the one `riftlab demo` would take for the Rift (the same choice as the demo's).
void printMonitors(const tracker::hid::DeviceInfo& info, const std::string& wanted) {
    const std::vector<platform::MonitorInfo> monitors = platform::listMonitors();
    if (monitors.empty()) {
        std::printf("monitors:           none (%s)\n",
                    platform::displayAvailable() ? "GLFW lists none" : "no display: DISPLAY is not set");
        return;
    }
    for (std::size_t k = 0; k < monitors.size(); ++k) {
        const platform::MonitorInfo& m = monitors[k];
        std::printf("monitor #%zu:         %s, %dx%d at %d,%d, %d Hz, %d x %d mm%s\n", k, m.name.c_str(), m.width_px,
                    m.height_px, m.x, m.y, m.refresh_hz, m.width_mm, m.height_mm, m.primary ? ", primary" : "");
    }
    const DisplayOpticsChoice d = displayOpticsFromReport(info);
    auto choice = platform::chooseHmdMonitor(monitors, d.optics.h_resolution_px, d.optics.v_resolution_px,
                                             d.optics.h_screen_size_m * 1e3, d.optics.v_screen_size_m * 1e3, wanted);
    std::printf("%s\n", choice ? choice->line.c_str() : choice.error().message.c_str());
}

}  // namespace

int runInfo(const InfoOptions& o) {
    tracker::hid::DeviceParams p;
    p.report_rate_hz = o.rate_hz;
    if (o.source == "device") {  // before riftlab opens it: the probe must find it free
        const std::vector<Dk1Node> nodes = probeDk1Nodes(tracker::hid::realHidApi());
        std::fputs(describeDk1Nodes(nodes, tracker::hid::realHidApi().name).c_str(), stdout);
        std::fflush(stdout);
        const bool any_opens = std::any_of(nodes.begin(), nodes.end(),
                                           [](const Dk1Node& n) { return n.oculus && n.access == NodeAccess::kOpens; });
        if (!any_opens) {  // said above, with what to do; the open would only repeat it
            printMonitors(tracker::hid::DeviceInfo{}, o.hmd_monitor);
            std::fflush(stdout);
            std::cerr << "riftlab info: " << (nodes.empty() ? "no DK1 found" : "no DK1 that this user can open")
                      << " (see the hidraw node line above)\n";
            return kExitFailure;
        }
    }
    Expected<std::unique_ptr<DeviceSource>> s = o.source == "emulator"
                                                    ? DeviceSource::openEmulatorScenario("rest", 10.0, 1, false, p)
                                                    : DeviceSource::openDevice(p);
    if (!s) {
        std::cerr << "riftlab info: " << s.error().message << "\n";
        return kExitFailure;
    }
    printInfo((*s)->device().info(), p);
    printMonitors((*s)->device().info(), o.hmd_monitor);
    return kExitOk;
}

}  // namespace riftlab::app
