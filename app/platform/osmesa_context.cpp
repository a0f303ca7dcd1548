// Headless GL: OSMesa (Mesa 22.3, llvmpipe). The core profile needs OSMesaCreateContextAttribs; OSMesaCreateContext
// only gives a compatibility 2.1/3.0 context. GL/osmesa.h pulls in GL/gl.h, so this file does not include glad.
// libOSMesa is loaded (dlopen) the first time a context is made, not linked: it brings LLVM, whose relocations cost
// every riftlab process about 30 MB of resident memory and 50 ms at start, commands that never render included.
#include <GL/osmesa.h>
#include <dlfcn.h>

#include <mutex>
#include <string>
#include <vector>

#include "app/platform/gl_context.hpp"

namespace riftlab::app::platform {

namespace {

// The OSMesa entry points riftlab uses (and glFinish, which this file cannot take from glad), from the library
// loaded at run time.
struct OsmesaApi {
    decltype(&::OSMesaCreateContextAttribs) createContextAttribs = nullptr;
    decltype(&::OSMesaMakeCurrent) makeCurrent = nullptr;
    decltype(&::OSMesaDestroyContext) destroyContext = nullptr;
    decltype(&::OSMesaGetCurrentContext) getCurrentContext = nullptr;
    decltype(&::OSMesaGetProcAddress) getProcAddress = nullptr;
    decltype(&::glFinish) finish = nullptr;
    std::string error;  // why it could not be loaded ("" when loaded)
};

template <class F>
bool symbol(void* lib, const char* name, F& out) {
    out = reinterpret_cast<F>(dlsym(lib, name));
    return out != nullptr;
}

// Loaded once per process and never unloaded (contexts and the glad pointers into it live until exit).
const OsmesaApi& osmesa() {
    static OsmesaApi api;
    static std::once_flag once;
    std::call_once(once, [] {
        void* lib = dlopen("libOSMesa.so.8", RTLD_NOW | RTLD_LOCAL);
        if (lib == nullptr) lib = dlopen("libOSMesa.so", RTLD_NOW | RTLD_LOCAL);
        if (lib == nullptr) {
            const char* why = dlerror();
            api.error = std::string("cannot load libOSMesa.so.8 (") + (why ? why : "?") +
                        "); it is in Debian's libosmesa6 (scripts/setup.sh installs it)";
            return;
        }
        if (!symbol(lib, "OSMesaCreateContextAttribs", api.createContextAttribs) ||
            !symbol(lib, "OSMesaMakeCurrent", api.makeCurrent) ||
            !symbol(lib, "OSMesaDestroyContext", api.destroyContext) ||
            !symbol(lib, "OSMesaGetCurrentContext", api.getCurrentContext) ||
            !symbol(lib, "OSMesaGetProcAddress", api.getProcAddress) || !symbol(lib, "glFinish", api.finish)) {
            api.error = "libOSMesa.so.8 lacks OSMesaCreateContextAttribs (Mesa older than 12?)";
            api.createContextAttribs = nullptr;
        }
    });
    return api;
}

// glad's loader calls this with each GL function's name.
render::GlProc osmesaProc(const char* name) { return reinterpret_cast<render::GlProc>(osmesa().getProcAddress(name)); }

class OsmesaContext final : public GlContext {
public:
    OsmesaContext(OSMesaContext ctx, int width, int height)
        : ctx_(ctx), width_(width), height_(height), buffer_(static_cast<size_t>(width) * height * 4) {}
    ~OsmesaContext() override { osmesa().destroyContext(ctx_); }
    OsmesaContext(const OsmesaContext&) = delete;
    OsmesaContext& operator=(const OsmesaContext&) = delete;

    bool bind() { return osmesa().makeCurrent(ctx_, buffer_.data(), GL_UNSIGNED_BYTE, width_, height_) == GL_TRUE; }
    void setInfo(const render::GlInfo& info) { gl_info_ = info; }
    bool headless() const override { return true; }
    int width() const override { return width_; }
    int height() const override { return height_; }
    void present() override { osmesa().finish(); }
    bool poll() override { return true; }
    void makeCurrent() override {
        if (osmesa().getCurrentContext() != ctx_) bind();
    }
    void doneCurrent() override {
        if (osmesa().getCurrentContext() == ctx_) osmesa().makeCurrent(nullptr, nullptr, 0, 0, 0);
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
    const int attribs[] = {OSMESA_FORMAT,
                           OSMESA_RGBA,
                           OSMESA_DEPTH_BITS,
                           24,
                           OSMESA_STENCIL_BITS,
                           8,
                           OSMESA_PROFILE,
                           OSMESA_CORE_PROFILE,
                           OSMESA_CONTEXT_MAJOR_VERSION,
                           3,
                           OSMESA_CONTEXT_MINOR_VERSION,
                           3,
                           0};
    const OsmesaApi& api = osmesa();
    if (api.createContextAttribs == nullptr) return makeError(ErrorCode::kUnsupported, "headless GL: " + api.error);
    OSMesaContext ctx = api.createContextAttribs(attribs, nullptr);
    if (ctx == nullptr) {
        return makeError(ErrorCode::kUnsupported,
                         "OSMesa could not create an OpenGL 3.3 core context (is Mesa's libOSMesa with llvmpipe "
                         "installed? see scripts/setup.sh)");
    }
    auto context = std::make_unique<OsmesaContext>(ctx, width, height);
    if (!context->bind()) return makeError(ErrorCode::kUnsupported, "OSMesaMakeCurrent failed");
    auto info = render::loadGl(&osmesaProc);
    if (!info) return info.error();
    context->setInfo(*info);
    return std::unique_ptr<GlContext>(std::move(context));
}

}  // namespace riftlab::app::platform
