// `riftlab render`: its options; the command is app/commands/render.hpp (runRender).
#include <memory>

#include "app/cli/commands.hpp"
#include "app/commands/render.hpp"

namespace riftlab::app {

void addRenderCommand(CLI::App& app, CommandContext& ctx) {
    auto opts = std::make_shared<demo::RenderOptions>();
    CLI::App* sub =
        app.add_subcommand("render", "DK1 stereo view with distortion and timewarp (window or headless PNG)");
    sub->add_flag("--headless", opts->headless, "Render offscreen with OSMesa (no display, no GPU needed)");
    sub->add_option("--pose", opts->pose, "Fixed head orientation in degrees, e.g. yaw=30,pitch=-10,roll=5");
    sub->add_option("--warp", opts->warp,
                    "Fixed-pose timewarp test: the display pose is the render pose turned by this (with --timewarp)");
    sub->add_option("--out", opts->out, "PNG file (one frame) or folder (with --source: frame_NNNN.png)");
    sub->add_option("--source", opts->source, "Sample source: sim[:SCENARIO] | emulator | replay:FILE | ...");
    sub->add_option("--frames", opts->frames, "Frames to render with --source (window: 0 = until closed)")
        ->check(CLI::NonNegativeNumber);
    sub->add_option("--width", opts->width, "Output width, px (DK1: 1280)")->check(CLI::Range(16, 8192));
    sub->add_option("--height", opts->height, "Output height, px (DK1: 800)")->check(CLI::Range(16, 8192));
    sub->add_flag("--no-distortion", opts->no_distortion, "Show the eye buffers without the barrel distortion");
    sub->add_flag("--no-chroma", opts->no_chroma, "No chromatic aberration correction");
    sub->add_flag("--no-ipd", opts->no_ipd, "Both eyes at the centre eye (no stereo parallax)");
    sub->add_option("--ipd", opts->ipd_m, "Interpupillary distance, m")
        ->check(finiteNumber(0.0, 0.2, false, "0 to 0.2 m"));
    sub->add_flag("--timewarp", opts->timewarp, "Re-read the pose before distortion and rotate the image");
    sub->add_option("--timewarp-mode", opts->timewarp_mode, "scanline (interpolate over scan-out) or frame")
        ->check(CLI::IsMember({"scanline", "frame"}));
    sub->add_option("--render-scale", opts->render_scale, "Extra factor on the eye-buffer size (1 = distortion scale)")
        ->check(finiteNumber(0.1, 4.0, false, "0.1 to 4"));
    sub->add_option("--shader-dir", opts->shader_dir,
                    "Folder of scene.* and distortion.* shaders (default: <data dir>/shaders)");
    sub->add_option("--scene", opts->scene, "Scene description file (default: <data dir>/assets/scene.txt)");
    sub->add_flag("--ui", opts->ui, "Draw an ImGui overlay (headless too)");
    sub->add_flag("--quiet", opts->quiet, "Only the summary line");
    sub->callback([opts, &ctx] {
        if (ctx.parse_only) return;
        ctx.exit_code = demo::runRender(*opts);
    });
}

}  // namespace riftlab::app
