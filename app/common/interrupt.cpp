#include "app/common/interrupt.hpp"

#include <csignal>

namespace riftlab::app {

namespace {
volatile std::sig_atomic_t g_signal = 0;
extern "C" void onInterrupt(int sig) { g_signal = sig; }
}  // namespace

void installInterruptHandlers() {
    struct sigaction sa {};
    sa.sa_handler = onInterrupt;
    sigemptyset(&sa.sa_mask);
    sa.sa_flags = 0;  // no SA_RESTART: a blocking read returns so the loop sees the signal
    sigaction(SIGINT, &sa, nullptr);
    sigaction(SIGTERM, &sa, nullptr);
    sigaction(SIGHUP, &sa, nullptr);  // a closed terminal: the same as SIGTERM (issue 27 item 12)
}

int interruptSignal() { return g_signal; }
int interruptExitCode() { return g_signal ? 128 + g_signal : 0; }
const char* interruptSignalName() {
    return g_signal == SIGINT ? "SIGINT" : g_signal == SIGTERM ? "SIGTERM" : g_signal == SIGHUP ? "SIGHUP" : "";
}

}  // namespace riftlab::app
