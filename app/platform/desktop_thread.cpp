#include "app/platform/desktop_thread.hpp"

#include <chrono>

namespace riftlab::app::platform {

namespace {

struct ImDrawListDelete {
    void operator()(ImDrawList* list) const { IM_DELETE(list); }
};

}  // namespace

// A deep copy of one frame's draw data (ImGui's own lists are rebuilt by the next frame on the loop's thread).
struct DesktopThread::Job {
    std::vector<std::unique_ptr<ImDrawList, ImDrawListDelete>> lists;
    std::vector<ImDrawList*> pointers;
    ImDrawData data;
    int width_px = 0, height_px = 0;
    GLsync ready = nullptr;
    bool read_back = false;
};

Expected<std::unique_ptr<DesktopThread>> DesktopThread::start(GlContext& window, GlContext& caller, bool threaded) {
    std::unique_ptr<DesktopThread> d(new DesktopThread(window, caller, threaded));
    if (!threaded) {
        window.makeCurrent();
        auto ok = d->backend_.initDrawOnly();
        caller.makeCurrent();
        if (!ok) return ok.error();
        return d;
    }
    d->thread_ = std::thread([p = d.get()] { p->run(); });
    std::unique_lock lock(d->mutex_);
    d->wake_.wait(lock, [&] { return d->started_; });
    if (!d->start_error_.empty()) {
        lock.unlock();
        d->thread_.join();
        return makeError(ErrorCode::kUnsupported, "the desktop window's thread: " + d->start_error_);
    }
    return d;
}

DesktopThread::DesktopThread(GlContext& window, GlContext& caller, bool threaded)
    : window_(window), caller_(caller), threaded_(threaded) {}

DesktopThread::~DesktopThread() {
    if (!threaded_) {
        window_.makeCurrent();
        if (done_ != nullptr) glDeleteSync(done_);
        backend_.shutdown();
        caller_.makeCurrent();
        return;
    }
    if (thread_.joinable()) {
        {
            std::lock_guard lock(mutex_);
            stop_ = true;
        }
        wake_.notify_all();
        thread_.join();
    }
}

void DesktopThread::run() {
    window_.makeCurrent();
    auto ok = backend_.initDrawOnly();
    {
        std::lock_guard lock(mutex_);
        started_ = true;
        if (!ok) start_error_ = ok.error().message;
    }
    wake_.notify_all();
    if (!ok) {
        window_.doneCurrent();
        return;
    }
    for (;;) {
        std::unique_ptr<Job> job;
        {
            std::unique_lock lock(mutex_);
            wake_.wait(lock, [&] { return stop_ || job_ != nullptr; });
            if (job_ == nullptr) break;  // stop, with nothing left to draw
            job = std::move(job_);
        }
        draw(*job);
        {
            std::lock_guard lock(mutex_);
            busy_ = false;
        }
        wake_.notify_all();
    }
    if (done_ != nullptr) glDeleteSync(done_);
    done_ = nullptr;
    backend_.shutdown();
    window_.doneCurrent();
}

// On the desktop context's thread (or inline): wait for the mirror on the GPU, draw, fence, read back, swap.
void DesktopThread::draw(Job& job) {
    const auto t0 = std::chrono::steady_clock::now();
    if (job.ready != nullptr) {
        glWaitSync(job.ready, 0, GL_TIMEOUT_IGNORED);
        glDeleteSync(job.ready);
    }
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    glViewport(0, 0, job.width_px, job.height_px);
    glClearColor(0.08f, 0.08f, 0.09f, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT);
    backend_.render(&job.data);
    GLsync done = glFenceSync(GL_SYNC_GPU_COMMANDS_COMPLETE, 0);
    glFlush();  // the fence must reach the GPU for the other context's wait to end
    render::Image picture;
    if (job.read_back) picture = render::readPixels(0, job.width_px, job.height_px);
    window_.present();
    const double cost_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::lock_guard lock(mutex_);
    if (done_ != nullptr) glDeleteSync(done_);
    done_ = done;
    if (job.read_back) picture_ = std::move(picture);
    costs_s_.push_back(cost_s);
    last_cost_s_ = cost_s;
}

bool DesktopThread::idle() const {
    std::lock_guard lock(mutex_);
    return !busy_;
}

void DesktopThread::waitIdle() {
    std::unique_lock lock(mutex_);
    wake_.wait(lock, [&] { return !busy_; });
}

void DesktopThread::submit(const ImDrawData& draw_data, int width_px, int height_px, GLsync ready, bool read_back) {
    waitIdle();
    auto job = std::make_unique<Job>();
    job->data = draw_data;
    for (int n = 0; n < draw_data.CmdListsCount; ++n) {
        job->lists.emplace_back(draw_data.CmdLists[n]->CloneOutput());
        job->pointers.push_back(job->lists.back().get());
    }
    job->data.CmdLists = job->pointers.data();
    job->data.CmdListsCount = static_cast<int>(job->pointers.size());
    job->width_px = width_px;
    job->height_px = height_px;
    job->ready = ready;
    job->read_back = read_back;
    if (!threaded_) {
        window_.makeCurrent();
        busy_ = true;
        draw(*job);
        busy_ = false;
        caller_.makeCurrent();
        return;
    }
    {
        std::lock_guard lock(mutex_);
        job_ = std::move(job);
        busy_ = true;
    }
    wake_.notify_all();
}

render::Image DesktopThread::readBack() {
    waitIdle();
    std::lock_guard lock(mutex_);
    return std::move(picture_);
}

GLsync DesktopThread::takeDoneFence() {
    std::lock_guard lock(mutex_);
    GLsync done = done_;
    done_ = nullptr;
    return done;
}

std::vector<double> DesktopThread::takeCostsS() {
    std::lock_guard lock(mutex_);
    return std::exchange(costs_s_, {});
}

double DesktopThread::lastCostS() const {
    std::lock_guard lock(mutex_);
    return last_cost_s_;
}

}  // namespace riftlab::app::platform
