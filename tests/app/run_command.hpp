// For the tests that run the riftlab binary: a command line run through sh, with what it prints (stdout and
// stderr, in order) and its exit code (-1 when it did not exit normally).
#pragma once

#include <sys/wait.h>

#include <catch2/catch.hpp>
#include <cstdio>
#include <string>

namespace riftlab::test {

struct Run {
    int exit_code = -1;
    std::string output;
};

inline Run runShell(const std::string& command) {
    Run r;
    FILE* p = ::popen((command + " 2>&1").c_str(), "r");
    REQUIRE(p != nullptr);
    char buf[4096];
    std::size_t n = 0;
    while ((n = std::fread(buf, 1, sizeof buf, p)) > 0) r.output.append(buf, n);
    const int status = ::pclose(p);
    r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    return r;
}

}  // namespace riftlab::test
