// Headless GL: OSMesa (Mesa 22.3, llvmpipe). The core profile needs OSMesaCreateContextAttribs; OSMesaCreateContext
// only gives a compatibility 2.1/3.0 context. GL/osmesa.h pulls in GL/gl.h, so this file does not include glad.
#include <GL/osmesa.h>

#include <vector>

#include "app/platform/gl_context.hpp"

namespace riftlab::app::platform {

namespace {

class OsmesaContext final : public GlContext {
public:
    OsmesaContext(OSMesaContext ctx, int width, int height)
        : ctx_(ctx), width_(width), height_(height), buffer_(static_cast<size_t>(width) * height * 4) {}
    ~OsmesaContext() override { OSMesaDestroyContext(ctx_); }
    OsmesaContext(const OsmesaContext&) = delete;
    OsmesaContext& operator=(const OsmesaContext&) = delete;

    bool bind() { return OSMesaMakeCurrent(ctx_, buffer_.data(), GL_UNSIGNED_BYTE, width_, height_) == GL_TRUE; }
    void setInfo(const render::GlInfo& info) { gl_info_ = info; }
    bool headless() const override { return true; }
    int width() const override { return width_; }
    int height() const override { return height_; }
    void present() override { glFinish(); }
    bool poll() override { return true; }
    void makeCurrent() override {
        if (OSMesaGetCurrentContext() != ctx_) bind();
    }
    void doneCurrent() override {
        if (OSMesaGetCurrentContext() == ctx_) OSMesaMakeCurrent(nullptr, nullptr, 0, 0, 0);
    }

private:
    OSMesaContext ctx_;
    int width_;
    int height_;
    std::vector<unsigned char> buffer_;
};

}  // namespace

Expected<std::unique_ptr<GlContext>> createOsmesaContext(int width, int height) {
    if (width <= 0 || height <= 0) return makeError(ErrorCode::kInvalidArgument, "OSMesa buffer size must be positive");
    const int attribs[] = {OSMESA_FORMAT, OSMESA_RGBA,
                           OSMESA_DEPTH_BITS, 24,
                           OSMESA_STENCIL_BITS, 8,
                           OSMESA_PROFILE, OSMESA_CORE_PROFILE,
                           OSMESA_CONTEXT_MAJOR_VERSION, 3,
                           OSMESA_CONTEXT_MINOR_VERSION, 3,
                           0};
    OSMesaContext ctx = OSMesaCreateContextAttribs(attribs, nullptr);
    if (ctx == nullptr) {
        return makeError(ErrorCode::kUnsupported,
                         "OSMesa could not create an OpenGL 3.3 core context (is Mesa's libOSMesa with llvmpipe "
                         "installed? see scripts/setup.sh)");
    }
    auto context = std::make_unique<OsmesaContext>(ctx, width, height);
    if (!context->bind()) return makeError(ErrorCode::kUnsupported, "OSMesaMakeCurrent failed");
    auto info = render::loadGl(reinterpret_cast<render::GlGetProcAddress>(&OSMesaGetProcAddress));
    if (!info) return info.error();
    context->setInfo(*info);
    return std::unique_ptr<GlContext>(std::move(context));
}

}  // namespace riftlab::app::platform
