// StereoRendererGLTest: the DK1 stereo renderer on OSMesa (llvmpipe) at 320 x 200, compared with golden PNGs, plus
// checks of the distortion shader and timewarp against the C++ model (render/stereo_math.hpp).
// RIFTLAB_UPDATE_GOLDEN=1 rewrites the goldens (review the images before committing them).
#include <imgui.h>

#include <catch2/catch.hpp>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/vec2.hpp>
#include <memory>
#include <optional>

#include "app/platform/gl_context.hpp"
#include "app/platform/imgui_gl_backend.hpp"
#include "app/platform/overlay_demo.hpp"
#include "image_compare.hpp"
#include "render/gl_loader.hpp"
#include "render/image.hpp"
#include "render/renderer.hpp"
#include "render/scene.hpp"
#include "render/scene_description.hpp"

using namespace riftlab;
using namespace riftlab::render;

namespace {

constexpr int kWidth = 320;
constexpr int kHeight = 200;

// Thresholds (8-bit channel deltas). The goldens come from the same Mesa 22.3 llvmpipe the CI runs, so most pixels
// match exactly; what can move between CPUs is float rounding in rasterization and in the distortion shader's
// sample positions, which flips single edge pixels of the eye buffer. After the ~1.7x bilinear downsampling of the
// distortion pass such a flip changes an output pixel by at most about half the local edge contrast, so:
//  - max 128: a flipped edge pixel (up to half of a 255 contrast) passes, a missing or moved object does not
//    always exceed this alone, which is why the mean is the main criterion;
//  - mean 0.6: a 1 deg yaw error already gives a mean above 2 on this scene (checked by the "thresholds detect"
//    test below), while rounding noise stays well under 0.1.
constexpr int kMaxDelta = test::kGoldenMaxDelta;       // 128 (image_compare.hpp)
constexpr double kMeanDelta = test::kGoldenMeanDelta;  // 0.6

std::string goldenPath(const std::string& name) { return std::string(RIFTLAB_GOLDEN_DIR) + "/" + name + ".png"; }

bool updateRequested() {
    const char* v = std::getenv("RIFTLAB_UPDATE_GOLDEN");
    return v != nullptr && std::string(v) == "1";
}

struct Harness {
    std::unique_ptr<app::platform::GlContext> context;
    std::unique_ptr<StereoRenderer> renderer;
    RenderTarget target;

    explicit Harness(const StereoParams& params = {}, int w = kWidth, int h = kHeight,
                     const std::string& scene_path = std::string(RIFTLAB_ASSET_DIR) + "/scene.txt") {
        auto ctx = app::platform::createOsmesaContext(w, h);
        if (!ctx) FAIL("OSMesa: " << ctx.error().message);
        context = std::move(*ctx);
        RenderConfig config;
        config.output_width_px = w;
        config.output_height_px = h;
        config.scene_path = scene_path;
        auto r = StereoRenderer::create(config, params);
        if (!r) FAIL("renderer: " << r.error().message);
        renderer = std::move(*r);
        auto t = makeRenderTarget(w, h, false);
        if (!t) FAIL("target: " << t.error().message);
        target = std::move(*t);
    }

    HeadPose pose(double yaw, double pitch, double roll) const {
        HeadPose p;
        p.world_from_head = orientationFromYawPitchRollDeg(yaw, pitch, roll);
        p.head_world.y = renderer->scene().description().eye_height_m;
        return p;
    }

    // Scene at `rendered`; with warp_start (and warp_end, default the same) the distortion pass timewarps.
    Image render(const HeadPose& rendered, const std::optional<HeadPose>& warp_start = std::nullopt,
                 const std::optional<HeadPose>& warp_end = std::nullopt) {
        const std::array<HeadPose, 2> scene = {rendered, rendered};
        renderer->renderEye(Eye::kLeft, rendered);
        renderer->renderEye(Eye::kRight, rendered);
        if (warp_start) {
            const HeadPose end = warp_end ? *warp_end : *warp_start;
            const std::array<HeadPose, 2> ws = {*warp_start, *warp_start}, we = {end, end};
            renderer->distort(target.framebuffer.id(), scene, &ws, &we);
        } else {
            renderer->distort(target.framebuffer.id(), scene, nullptr, nullptr);
        }
        const std::string errors = glErrors();
        CHECK(errors.empty());
        return readPixels(target.framebuffer.id(), target.width, target.height);
    }
};

void checkGolden(const std::string& name, const Image& actual) {
    if (updateRequested()) {
        std::filesystem::create_directories(RIFTLAB_GOLDEN_DIR);
        REQUIRE(writePng(goldenPath(name), actual).ok());
        WARN("golden " << name << " rewritten (RIFTLAB_UPDATE_GOLDEN=1)");
        return;
    }
    auto expected = readPng(goldenPath(name));
    INFO((expected.ok() ? "" : expected.error().message) << " (run with RIFTLAB_UPDATE_GOLDEN=1 to create it)");
    REQUIRE(expected.ok());
    const test::ImageDelta d = test::compareImages(actual, *expected);
    REQUIRE(d.same_size);
    INFO(name << ": max delta " << d.max_delta << " (limit " << kMaxDelta << "), mean delta " << d.mean_delta
              << " (limit " << kMeanDelta << ")");
    const bool pass = d.max_delta <= kMaxDelta && d.mean_delta <= kMeanDelta;
    if (!pass) {
        const std::string dir = RIFTLAB_GOLDEN_OUT_DIR;
        std::filesystem::create_directories(dir);
        (void)writePng(dir + "/" + name + ".actual.png", actual);
        (void)writePng(dir + "/" + name + ".diff.png", d.diff);
        WARN("wrote " << dir << "/" << name << ".actual.png and .diff.png");
    }
    CHECK(d.max_delta <= kMaxDelta);
    CHECK(d.mean_delta <= kMeanDelta);
}

}  // namespace

TEST_CASE("OSMesa gives a GL 3.3+ core context on llvmpipe", "[render_gl][golden]") {
    auto ctx = app::platform::createOsmesaContext(64, 64);
    INFO((ctx.ok() ? "" : ctx.error().message));
    REQUIRE(ctx.ok());
    const GlInfo& info = (*ctx)->glInfo();
    CHECK(info.version_major * 10 + info.version_minor >= 33);
    INFO("GL_RENDERER " << info.renderer);
    CHECK(info.renderer.find("llvmpipe") != std::string::npos);
}

TEST_CASE("Golden: identity pose", "[render_gl][golden]") {
    Harness h;
    checkGolden("identity", h.render(h.pose(0, 0, 0)));
}

TEST_CASE("Golden: yaw 30 deg (turned left, west wall in view)", "[render_gl][golden]") {
    Harness h;
    checkGolden("yaw30", h.render(h.pose(30, 0, 0)));
}

TEST_CASE("Golden: pitch -20 deg (looking down at the grid)", "[render_gl][golden]") {
    Harness h;
    checkGolden("pitch-20", h.render(h.pose(0, -20, 0)));
}

TEST_CASE("Golden: roll 15 deg (horizon tilted)", "[render_gl][golden]") {
    Harness h;
    checkGolden("roll15", h.render(h.pose(0, 0, 15)));
}

TEST_CASE("Golden: yaw 30, pitch -10, roll 5 (the CLI example)", "[render_gl][golden]") {
    Harness h;
    checkGolden("ypr_30_-10_5", h.render(h.pose(30, -10, 5)));
}

TEST_CASE("Golden: distortion off", "[render_gl][golden]") {
    StereoParams p;
    p.distortion_enabled = false;
    Harness h(p);
    checkGolden("distortion_off", h.render(h.pose(0, 0, 0)));
}

TEST_CASE("Golden: chroma correction off", "[render_gl][golden]") {
    StereoParams p;
    p.chroma_enabled = false;
    Harness h(p);
    checkGolden("chroma_off", h.render(h.pose(0, 0, 0)));
}

TEST_CASE("Golden: IPD 80 mm", "[render_gl][golden]") {
    StereoParams p;
    p.ipd_m = 0.080;
    Harness h(p);
    checkGolden("ipd_080", h.render(h.pose(0, 0, 0)));
}

TEST_CASE("Golden: timewarp by a known 5 deg yaw", "[render_gl][golden][timewarp]") {
    Harness h;
    checkGolden("timewarp_yaw5", h.render(h.pose(0, 0, 0), h.pose(5, 0, 0)));
}

TEST_CASE("Golden: per-scan-line timewarp, 0 deg at the top to 10 deg yaw at the bottom",
          "[render_gl][golden][timewarp]") {
    Harness h;
    checkGolden("timewarp_scanline", h.render(h.pose(0, 0, 0), h.pose(0, 0, 0), h.pose(10, 0, 0)));
}

TEST_CASE("Golden: ImGui overlay drawn with the glad backend", "[render_gl][golden][imgui]") {
    Harness h;
    const Image base = h.render(h.pose(0, 0, 0));
    ImGui::CreateContext();
    ImGui::GetIO().IniFilename = nullptr;
    ImGui::StyleColorsDark();
    {
        app::platform::ImGuiGlBackend backend;
        auto ok = backend.init();
        INFO((ok.ok() ? "" : ok.error().message));
        REQUIRE(ok.ok());
        glBindFramebuffer(GL_FRAMEBUFFER, h.target.framebuffer.id());
        backend.newFrame();
        app::platform::headlessNewFrame(kWidth, kHeight, 1.0f / 60.0f);
        ImGui::NewFrame();
        app::platform::drawOverlayDemo("pose yaw=0,pitch=0,roll=0", "headless (OSMesa)");
        ImGui::Render();
        backend.render(ImGui::GetDrawData());
        CHECK(glErrors().empty());
        const Image ui = readPixels(h.target.framebuffer.id(), kWidth, kHeight);
        // The overlay changed the window's area and left the rest of the frame alone.
        CHECK(test::meanDeltaIn(ui, base, 20, 20, 270, 120) > 10.0);
        CHECK(test::meanDeltaIn(ui, base, 290, 150, 320, 200) == 0.0);
        checkGolden("imgui_overlay", ui);
        backend.shutdown();
    }
    ImGui::DestroyContext();
}

TEST_CASE("Golden thresholds detect a 1 deg yaw error", "[render_gl][golden]") {
    // If this fails the thresholds are too loose to catch a tracking error of 1 deg.
    Harness h;
    const Image a = h.render(h.pose(0, 0, 0));
    const Image b = h.render(h.pose(1, 0, 0));
    const test::ImageDelta d = test::compareImages(a, b);
    INFO("1 deg yaw: max " << d.max_delta << ", mean " << d.mean_delta);
    CHECK((d.max_delta > kMaxDelta || d.mean_delta > kMeanDelta));
    // And rendering is repeatable in one process (no state leaks from frame to frame).
    const test::ImageDelta same = test::compareImages(a, h.render(h.pose(0, 0, 0)));
    CHECK(same.max_delta == 0);
}

namespace {

// A black room with one small white cube at marker_world (no grid, cross or walls to see). One file per marker:
// ctest -j runs the test cases as separate processes, which must not share (and rewrite) one file.
std::string writeMarkerScene(const glm::vec3& marker_world) {
    char name[96];
    std::snprintf(name, sizeof(name), "/marker_scene_%.3f_%.3f_%.3f.txt", marker_world.x, marker_world.y,
                  marker_world.z);
    const std::string path = std::string(RIFTLAB_GOLDEN_OUT_DIR) + name;
    std::filesystem::create_directories(RIFTLAB_GOLDEN_OUT_DIR);
    std::FILE* f = std::fopen(path.c_str(), "w");
    REQUIRE(f != nullptr);
    std::fprintf(f,
                 "room 12 3.5\nfloor 0 0 0\nceiling 0 0 0\nclear 0 0 0\ngrid 1 0.01 0 0 0\ncross 2 0.1 0 0 0\n"
                 "cube %.4f %.4f %.4f 0.03 1 1 1\n",
                 marker_world.x, marker_world.y, marker_world.z);
    std::fclose(f);
    return path;
}

// Green-weighted centroid (px, image rows from the top) of one eye's half of the image.
glm::dvec2 centroid(const Image& img, Eye eye) {
    const int x_begin = eye == Eye::kLeft ? 0 : img.width / 2;
    double sx = 0, sy = 0, sw = 0;
    for (int y = 0; y < img.height; ++y) {
        for (int x = x_begin; x < x_begin + img.width / 2; ++x) {
            const double v = img.pixel(x, y)[1];
            sx += v * (x + 0.5);
            sy += v * (y + 0.5);
            sw += v;
        }
    }
    REQUIRE(sw > 0.0);
    return {sx / sw, sy / sw};
}

}  // namespace

TEST_CASE("Timewarp moves a frame rendered at yaw 0 to where a frame rendered at yaw 5 has its content",
          "[render_gl][timewarp]") {
    // IPD off: with it on, a yaw also moves each eye by up to ipd/2 sideways, a parallax that a rotation-only
    // timewarp does not (and should not try to) correct. Chroma off: one position for all channels.
    StereoParams p;
    p.ipd_enabled = false;
    p.chroma_enabled = false;
    const int w = 640, hgt = 400;
    Harness h(p, w, hgt, writeMarkerScene(glm::vec3(-0.2f, 1.9f, -3.0f)));
    const Image direct = h.render(h.pose(5, 0, 0));
    const Image stale = h.render(h.pose(0, 0, 0));
    const Image warped = h.render(h.pose(0, 0, 0), h.pose(5, 0, 0));
    for (Eye eye : {Eye::kLeft, Eye::kRight}) {
        const glm::dvec2 d = centroid(direct, eye), s = centroid(stale, eye), t = centroid(warped, eye);
        INFO("eye " << static_cast<int>(eye) << ": direct (" << d.x << ", " << d.y << "), stale (" << s.x << ", " << s.y
                    << "), timewarped (" << t.x << ", " << t.y << ")");
        CHECK(glm::length(s - d) > 10.0);  // 5 deg is about 15 px here: the stale frame is visibly off
        CHECK(glm::length(t - d) < 1.0);   // timewarp puts it back within a pixel
    }
}

TEST_CASE("The distortion shader puts a world point where the C++ model says", "[render_gl][distortion]") {
    const glm::vec3 marker(0.9f, 2.2f, -2.5f);
    StereoParams p;
    p.chroma_enabled = false;  // one position for all channels
    const int w = 640, hgt = 400;
    Harness h(p, w, hgt, writeMarkerScene(marker));
    const HeadPose pose = h.pose(0, 0, 0);
    const Image img = h.render(pose);
    for (Eye eye : {Eye::kLeft, Eye::kRight}) {
        const glm::dvec2 c = centroid(img, eye);
        const auto expected = outputPositionOfWorldPoint(p, h.renderer->derived(), eye, pose, marker);
        REQUIRE(expected);
        const double ex = expected->x * w, ey = (1.0 - expected->y) * hgt;  // image rows start at the top
        INFO("eye " << static_cast<int>(eye) << ": centroid (" << c.x << ", " << c.y << "), model (" << ex << ", " << ey
                    << ")");
        CHECK(std::abs(c.x - ex) < 1.0);
        CHECK(std::abs(c.y - ey) < 1.0);
    }
}

TEST_CASE("A shader compile error names the file and carries the driver log", "[render_gl]") {
    auto ctx = app::platform::createOsmesaContext(16, 16);
    REQUIRE(ctx.ok());
    const std::string dir = std::string(RIFTLAB_GOLDEN_OUT_DIR) + "/bad_shaders";
    std::filesystem::create_directories(dir);
    for (const char* f : {"scene.vert", "distortion.vert", "distortion.frag"}) {
        std::filesystem::copy_file(std::string(RIFTLAB_SHADER_DIR) + "/" + f, dir + "/" + f,
                                   std::filesystem::copy_options::overwrite_existing);
    }
    {
        std::FILE* fp = std::fopen((dir + "/scene.frag").c_str(), "w");
        REQUIRE(fp != nullptr);
        std::fputs("#version 330 core\nout vec4 o;\nvoid main() { o = vec4(undeclared_thing); }\n", fp);
        std::fclose(fp);
    }
    RenderConfig config;
    config.shader_dir = dir;
    auto r = StereoRenderer::create(config, StereoParams{});
    REQUIRE_FALSE(r.ok());
    CHECK(r.error().message.find("scene.frag") != std::string::npos);
    CHECK(r.error().message.find("undeclared_thing") != std::string::npos);
    config.shader_dir = dir + "/nowhere";
    auto missing = StereoRenderer::create(config, StereoParams{});
    REQUIRE_FALSE(missing.ok());
    CHECK(missing.error().code == ErrorCode::kNotFound);
}

TEST_CASE("Back to front without a depth buffer draws what the depth test draws", "[render_gl][scene][painter]") {
    constexpr int w = 400, h = 400;
    auto ctx = app::platform::createOsmesaContext(w, h);
    if (!ctx) FAIL("OSMesa: " << ctx.error().message);
    auto description = loadSceneDescription(std::string(RIFTLAB_ASSET_DIR) + "/scene.txt");
    REQUIRE(description.ok());
    auto scene = Scene::create(*description, RIFTLAB_SHADER_DIR);
    REQUIRE(scene.ok());
    REQUIRE((*scene)->layout().painter_ok);
    auto target = makeRenderTarget(w, h, true);
    REQUIRE(target.ok());
    const float near_m = 0.01f;
    const glm::mat4 clip_from_view = glm::perspective(glm::radians(100.0f), 1.0f, near_m, 2000.0f);
    const auto draw = [&](const glm::vec3& eye, double yaw, double pitch, bool back_to_front) {
        const glm::mat4 world_from_view =
            glm::translate(glm::mat4(1.0f), eye) * glm::mat4_cast(orientationFromYawPitchRollDeg(yaw, pitch, 0.0));
        const glm::mat4 clip_from_world = clip_from_view * glm::inverse(world_from_view);
        glBindFramebuffer(GL_FRAMEBUFFER, target->framebuffer.id());
        glViewport(0, 0, w, h);
        glClearColor(0.05f, 0.05f, 0.08f, 1.0f);
        glClearDepth(1.0);
        glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
        bool drew = false;
        if (back_to_front) {
            drew = (*scene)->drawBackToFront(clip_from_world, eye, near_m);
        } else {
            glEnable(GL_DEPTH_TEST);
            glDepthFunc(GL_LESS);
            (*scene)->draw(clip_from_world);
            glDisable(GL_DEPTH_TEST);
            drew = true;
        }
        return drew ? std::optional<Image>(readPixels(target->framebuffer.id(), w, h)) : std::nullopt;
    };
    struct View {
        glm::vec3 eye;
        double yaw, pitch;
    };
    std::vector<View> views;
    const float eye_h = (*scene)->description().eye_height_m;
    for (double yaw = 0.0; yaw < 360.0; yaw += 45.0) views.push_back({{0.0f, eye_h, 0.0f}, yaw, -15.0});
    // Looking up (the ceiling is the face left out), and 3 cm from a wall (none left out).
    for (double yaw = 0.0; yaw < 360.0; yaw += 90.0) views.push_back({{1.0f, eye_h, 2.0f}, yaw, 40.0});
    const float wall_x = (*description).room_half_size_m - 0.03f;
    views.push_back({{wall_x, eye_h, 0.0f}, -90.0, 0.0});
    // Close to each cube, looking at it from four sides (other cubes and the cross behind and beside it).
    for (const CubeDescription& cube : (*scene)->description().cubes) {
        for (double around = 0.0; around < 360.0; around += 90.0) {
            const double a = glm::radians(around);
            const float d = 3.0f * cube.half_size_m + 0.2f;
            const glm::vec3 eye = cube.center_world + glm::vec3(d * std::sin(a), 0.15f, d * std::cos(a));
            views.push_back({eye, around, -10.0});  // yaw `around` faces -z rotated: towards the cube
        }
    }
    views.push_back({{0.3f, 1.2f, -1.2f}, 20.0, 0.0});   // between the near cubes, the cross behind
    views.push_back({{4.0f, 0.4f, -6.0f}, 150.0, 5.0});  // low, at the height of the floor cubes
    long worst_pixels = 0;
    double worst_mean = 0.0;
    int left_out[3] = {0, 0, 0};  // none, floor, ceiling
    for (const View& v : views) {
        const glm::mat4 world_from_view = glm::translate(glm::mat4(1.0f), v.eye) *
                                          glm::mat4_cast(orientationFromYawPitchRollDeg(v.yaw, v.pitch, 0.0));
        const int face = (*scene)->faceLeftOut(clip_from_view * glm::inverse(world_from_view), v.eye, near_m);
        ++left_out[face + 1];
        if (v.pitch >= 40.0) CHECK(face == 1);
        if (v.pitch <= -10.0) CHECK(face == 0);
        if (v.eye.x == wall_x) CHECK(face == -1);
        const auto depth = draw(v.eye, v.yaw, v.pitch, false);
        const auto painter = draw(v.eye, v.yaw, v.pitch, true);
        INFO("eye (" << v.eye.x << ", " << v.eye.y << ", " << v.eye.z << ") yaw " << v.yaw << " pitch " << v.pitch);
        REQUIRE(painter);  // every view is inside the room and outside the cubes
        const test::ImageDelta d = test::compareImages(*painter, *depth);
        long differing = 0;
        for (size_t i = 0; i + 2 < depth->rgb.size(); i += 3) {
            differing += depth->rgb[i] != painter->rgb[i] || depth->rgb[i + 1] != painter->rgb[i + 1] ||
                         depth->rgb[i + 2] != painter->rgb[i + 2];
        }
        worst_pixels = std::max(worst_pixels, differing);
        worst_mean = std::max(worst_mean, d.mean_delta);
        // Allowed: the grid's 5 mm lift at the foot of the cubes on the floor (a few pixels of one row).
        CHECK(differing <= 40);
        CHECK(d.mean_delta < 0.02);
    }
    WARN(views.size() << " views (room face left out: none " << left_out[0] << ", floor " << left_out[1] << ", ceiling "
                      << left_out[2] << "): at most " << worst_pixels << " of " << w * h
                      << " pixels differ, mean delta " << worst_mean);
    CHECK_FALSE(draw({0.0f, eye_h, 13.0f}, 0.0, 0.0, true));  // outside the room: the caller uses the depth test
}
