// Who ran a command (issue 29, point 3): filled by main() into CommandContext, written into the eval commands'
// provenance.
#pragma once

#include <string>
#include <vector>

namespace riftlab::app {

struct RunIdentity {
    std::string version;                    // "0.1.0 (git abc123)"; empty where the CLI is built without main()
    std::vector<std::string> command_line;  // argv, riftlab first
};

}  // namespace riftlab::app
