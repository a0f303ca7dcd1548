// `riftlab render`: the DK1 stereo view. Headless (OSMesa) it writes one PNG for a fixed pose or a PNG sequence from
// a sample source, printing per frame the age of the newest sample behind each pose and the prediction horizon;
// with a display it opens a window (1280 x 800 by default). Times in s on the source's timeline.
#pragma once

#include <string>

namespace riftlab::app::demo {

struct RenderOptions {
    bool headless = false;
    std::string pose = "yaw=0,pitch=0,roll=0";
    std::string warp;  // fixed-pose timewarp test: extra rotation of the display pose against the rendered one
    std::string out;
    std::string source;
    int frames = 1;
    int width = 1280;
    int height = 800;
    bool no_distortion = false;
    bool no_chroma = false;
    bool no_ipd = false;
    double ipd_m = 0.064;
    bool timewarp = false;
    std::string timewarp_mode = "scanline";
    double render_scale = 1.0;
    std::string shader_dir;  // empty: <data dir>/shaders (render/data_dir.hpp)
    std::string scene;       // empty: <data dir>/assets/scene.txt
    bool ui = false;
    bool quiet = false;
};

// The whole command; returns the exit code (2: bad options).
int runRender(const RenderOptions& options);

}  // namespace riftlab::app::demo
