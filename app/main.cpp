// riftlab: head tracking for the Oculus Rift DK1 (LaValle et al., ICRA 2014) and the lab to tune it.
#include <iostream>
#include <string>
#include <vector>

#include "app/cli/cli.hpp"
#include "app/common/atomic_file.hpp"
#include "app/common/version.hpp"
#include "render/data_dir.hpp"

int main(int argc, char** argv) {
    using namespace riftlab::app;
    CLI::App app{
        "riftlab: head tracking for the Oculus Rift DK1, and the lab to tune it.\n"
        "With no subcommand, runs the demo (simulated head and headless rendering when there is no Rift "
        "or display).",
        "riftlab"};
    app.set_version_flag("--version", [] {
        auto data = riftlab::render::findDataDir();
        return std::string("riftlab ") + kVersion + " (git " + kGitRevision +
               ")\ndata: " + (data ? data->root.string() + " (" + data->found_by + ")" : data.error().message);
    });
    CommandContext ctx;
    ctx.identity.version = std::string(kVersion) + " (git " + kGitRevision + ")";
    ctx.identity.command_line.assign(argv, argv + argc);
    buildCli(app, ctx);
    installOutputSignalCleanup();  // temporary files removed on a signal that ends the process (issue 27)
    const int rc = parseAndRun(app, ctx, std::vector<std::string>(argv + 1, argv + argc), std::cout, std::cerr);
    return finishStdout(rc, "riftlab");  // a failed write to stdout is an error (issue 27 item 6)
}
