// `riftlab recover NAME.partial`: the log a killed `record` or `sim` left as NAME.partial, made whole and written to
// NAME (or --out); app/cli/cmd_recover.cpp declares the options.
#pragma once

#include <string>

namespace riftlab::app {

struct RecoverOptions {
    std::string partial;  // NAME.partial or NAME.partial.N
    std::string out;      // "": NAME
};

// Checks, recovers and writes the log, removes the partial; the summary on stdout, errors on stderr; returns the exit
// code (2: a name that is not NAME.partial[.N] without --out, or --out naming the partial itself).
int runRecover(const RecoverOptions& o);

}  // namespace riftlab::app
