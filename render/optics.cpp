#include "render/optics.hpp"

#include <cmath>
#include <sstream>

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

Expected<void> checkDisplayOptics(const DisplayOptics& o) {
    const auto bad = [](const char* field, double value, const char* range) -> Expected<void> {
        std::ostringstream m;
        m << "display optics: " << field << " = " << value << " is not " << range;
        return makeError(ErrorCode::kInvalidArgument, m.str());
    };
    const auto in = [](double v, double lo, double hi) { return std::isfinite(v) && v >= lo && v <= hi; };
    if (!in(o.h_resolution_px, 16, 16384)) return bad("h_resolution_px", o.h_resolution_px, "in [16, 16384]");
    if (!in(o.v_resolution_px, 16, 16384)) return bad("v_resolution_px", o.v_resolution_px, "in [16, 16384]");
    if (!in(o.h_screen_size_m, 0.02, 0.5)) return bad("h_screen_size_m", o.h_screen_size_m, "in [0.02, 0.5] m");
    if (!in(o.v_screen_size_m, 0.01, 0.5)) return bad("v_screen_size_m", o.v_screen_size_m, "in [0.01, 0.5] m");
    if (!(std::isfinite(o.v_screen_center_m) && o.v_screen_center_m > 0.0 && o.v_screen_center_m < o.v_screen_size_m)) {
        return bad("v_screen_center_m", o.v_screen_center_m, "inside the panel height");
    }
    if (!in(o.eye_to_screen_m, 0.01, 0.2)) return bad("eye_to_screen_m", o.eye_to_screen_m, "in [0.01, 0.2] m");
    if (!(std::isfinite(o.lens_separation_m) && o.lens_separation_m > 0.0 && o.lens_separation_m < o.h_screen_size_m)) {
        return bad("lens_separation_m", o.lens_separation_m, "inside the panel width");
    }
    for (double k : o.distortion_k) {
        if (!std::isfinite(k)) return bad("distortion_k", k, "finite");
    }
    if (!in(o.distortion_k[0], 0.5, 2.0)) return bad("distortion_k[0]", o.distortion_k[0], "in [0.5, 2]");
    for (double c : o.chroma_ab) {
        if (!std::isfinite(c)) return bad("chroma_ab", c, "finite");
    }
    if (!in(o.chroma_ab[0], 0.8, 1.2)) return bad("chroma_ab[0]", o.chroma_ab[0], "in [0.8, 1.2]");
    if (!in(o.chroma_ab[2], 0.8, 1.2)) return bad("chroma_ab[2]", o.chroma_ab[2], "in [0.8, 1.2]");
    const DerivedOptics d = deriveOptics(o);
    if (!in(d.distortion_scale, 1.0, 3.0)) return bad("derived distortion scale", d.distortion_scale, "in [1, 3]");
    if (!(std::isfinite(d.y_fov_rad) && d.y_fov_rad > 0.0 && d.y_fov_rad < M_PI)) {
        return bad("derived vertical FOV (rad)", d.y_fov_rad, "in (0, pi)");
    }
    return {};
}

}  // namespace riftlab::render
