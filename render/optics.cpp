#include "render/optics.hpp"

#include <cmath>

namespace riftlab::render {

double distortionFactor(const std::array<double, 4>& k, double r_squared) {
    return k[0] + r_squared * (k[1] + r_squared * (k[2] + r_squared * k[3]));
}

DerivedOptics deriveOptics(const DisplayOptics& optics) {
    DerivedOptics d;
    // The lens axis sits lens_separation/2 from the panel centre; the eye viewport centre sits h_screen_size/4 from
    // it. Their offset in units of the half eye viewport (h_screen_size/4) is the SDK's XCenterOffset.
    const double lens_shift_m = optics.h_screen_size_m / 4.0 - optics.lens_separation_m / 2.0;
    d.lens_center_offset = 4.0 * lens_shift_m / optics.h_screen_size_m;
    d.eye_aspect = (0.5 * optics.h_resolution_px) / optics.v_resolution_px;

    // Fit point (-1, 0): the eye viewport's outer edge, measured from the lens centre. The SDK's dy term is
    // fitY / (0.5 * 1280 / 800) with fitY = 0 here.
    const double dx = -1.0 - d.lens_center_offset;
    const double dy = 0.0;
    d.fit_radius = std::sqrt(dx * dx + dy * dy);
    const double r2 = d.fit_radius * d.fit_radius;
    d.distortion_scale = distortionFactor(optics.distortion_k, r2);  // = f(r_fit) / r_fit

    d.y_fov_rad = 2.0 * std::atan(0.5 * optics.v_screen_size_m * d.distortion_scale / optics.eye_to_screen_m);
    return d;
}

}  // namespace riftlab::render
