#include "app/commands/demo.hpp"

#include <iostream>

#include "app/common/exit_codes.hpp"
#include "app/config/config.hpp"

namespace riftlab::app {

namespace {

// --print-config / --save-config: the configuration only, no demo.
int configOnly(const demo::DemoOptions& o) {
    auto c = demo::loadDemoConfig(o);
    if (!c) {
        std::cerr << "riftlab demo: " << c.error().message << "\n";
        return kExitUsage;
    }
    if (o.print_config) {
        std::cout << formatConfigTable(c->config, o.print_format == "markdown");
        return kExitOk;
    }
    if (auto ok = saveConfig(c->path, c->config); !ok) {
        std::cerr << "riftlab demo: " << ok.error().message << "\n";
        return kExitFailure;
    }
    std::cout << "saved the configuration to " << c->path << "\n";
    return kExitOk;
}

}  // namespace

int runDemo(const demo::DemoOptions& options) {
    if (options.print_config || options.save_config) return configOnly(options);
    auto session = demo::DemoSession::open(options);
    if (!session) {
        std::cerr << "riftlab demo: " << session.error().message << "\n";
        return session.error().code == ErrorCode::kInvalidArgument ? kExitUsage : kExitFailure;
    }
    demo::StepResult r = demo::StepResult::kContinue;
    while (r == demo::StepResult::kContinue) r = (*session)->step();
    if (r == demo::StepResult::kFailed) {  // no CSV and no summary: the run did not finish
        std::cerr << "riftlab demo: " << (*session)->error() << "\n";
        return kExitFailure;
    }
    return (*session)->finish();
}

}  // namespace riftlab::app
