// DK1 display and lens constants (SDK 0.2.x defaults, docs dk1-reference.md section 4) and the values derived from
// them: lens centre offset, distortion scale, vertical FOV. Units: m for sizes; the distortion polynomial works on
// radii in the SDK's normalized eye-viewport units (the eye viewport spans [-1, 1] horizontally).
#pragma once

#include <array>

#include "base/expected.hpp"

namespace riftlab::render {

// What the device's display report (DK1 feature report 9) tells; the app fills it when a Rift is attached,
// otherwise these defaults are the DK1's.
struct DisplayOptics {
    int h_resolution_px = 1280;                                     // px, whole panel (both eyes side by side)
    int v_resolution_px = 800;                                      // px
    double h_screen_size_m = 0.14976;                               // m, panel width
    double v_screen_size_m = 0.0936;                                // m, panel height
    double v_screen_center_m = 0.0468;                              // m, lens axis height from the panel's bottom edge
    double eye_to_screen_m = 0.041;                                 // m, EyeToScreenDistance (7-inch DK1)
    double lens_separation_m = 0.0635;                              // m, distance between the two lens axes
    std::array<double, 4> distortion_k = {1.0, 0.22, 0.24, 0.0};    // f(r) = r (k0 + k1 r^2 + k2 r^4 + k3 r^6)
    std::array<double, 4> chroma_ab = {0.996, -0.004, 1.014, 0.0};  // red: c0 + c1 r^2, blue: c2 + c3 r^2
};

// Values derived from DisplayOptics (the SDK's StereoConfig), recomputed by deriveOptics().
struct DerivedOptics {
    double lens_center_offset = 0.0;  // XCenterOffset = ProjectionCenterOffset, in eye NDC units (DK1: 0.15198)
    double fit_radius = 0.0;          // normalized radius of the fit point (-1, 0) from the lens centre (DK1: 1.152)
    double distortion_scale = 1.0;    // S = f(r_fit) / r_fit (DK1: 1.7146); the render target is enlarged by S
    double y_fov_rad = 0.0;           // 2 atan(V/2 * S / eye_to_screen) (DK1: 2.197 rad = 125.9 deg)
    double eye_aspect = 0.8;          // per-eye width / height (640 / 800)
};

// The barrel polynomial's radial factor k0 + k1 r^2 + k2 r^4 + k3 r^6 (f(r) = r * factor).
double distortionFactor(const std::array<double, 4>& k, double r_squared);

// The SDK's derivation (fit point at the left edge of the eye viewport, OculusWorldDemo's choice).
DerivedOptics deriveOptics(const DisplayOptics& optics);

// Whether optics (e.g. from a device's display report) can be rendered with: every value finite and in a range an
// HMD panel and lens can have (resolution 16..16384 px, panel 2..50 cm wide and 1..50 cm high, lens axis height
// inside the panel, eye-to-screen 1..20 cm, lens separation inside the panel, K finite with k0 in [0.5, 2],
// chroma factors in [0.8, 1.2] at r = 0), and the derived distortion scale in [1, 3] with a FOV below 180 deg.
// Errors: kInvalidArgument naming the first bad field and its value.
Expected<void> checkDisplayOptics(const DisplayOptics& optics);

}  // namespace riftlab::render
