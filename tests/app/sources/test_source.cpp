// --source parsing and the factory: every form, the errors, and auto's first line.
#include <catch2/catch.hpp>

#include "app/sources/source_factory.hpp"

using namespace riftlab;
using namespace riftlab::app;
using Catch::Matchers::Contains;

TEST_CASE("source forms (--source) parse and print back", "[app][source]") {
    struct Case {
        const char* text;
        SourceKind kind;
        const char* arg;
    };
    const Case cases[] = {
        {"auto", SourceKind::kAuto, ""},
        {"device", SourceKind::kDevice, ""},
        {"emulator", SourceKind::kEmulator, ""},
        {"emulator:nod", SourceKind::kEmulator, "nod"},
        {"sim", SourceKind::kSim, ""},
        {"sim:fast_back_and_forth", SourceKind::kSim, "fast_back_and_forth"},
        {"replay:logs/run 1.csv", SourceKind::kReplay, "logs/run 1.csv"},
        {"replay:C:x.csv", SourceKind::kReplay, "C:x.csv"},  // only the first ':' separates
        {"raw:dump.bin", SourceKind::kRaw, "dump.bin"},
    };
    for (const Case& c : cases) {
        INFO(c.text);
        auto s = parseSourceSpec(c.text);
        REQUIRE(s.ok());
        CHECK(s->kind == c.kind);
        CHECK(s->arg == c.arg);
        CHECK(toString(*s) == c.text);
    }
}

TEST_CASE("source errors (--source) say what is accepted", "[app][source]") {
    for (const char* bad : {"", "rift", "auto:x", "device:1", "replay", "replay:", "raw:", "sim:", "Sim"}) {
        INFO(bad);
        auto s = parseSourceSpec(bad);
        REQUIRE_FALSE(s.ok());
        CHECK(s.error().code == ErrorCode::kInvalidArgument);
        CHECK_THAT(s.error().message, Contains("use one of: auto, device, emulator"));
    }
    CHECK_THAT(parseSourceSpec("replay:").error().message, Contains("needs a file name"));
    CHECK_THAT(parseSourceSpec("rift").error().message, Contains("unknown source 'rift'"));
}

TEST_CASE("the factory opens the simulated head and logs, and auto says what it uses", "[app][source]") {
    SourceOptions o;
    o.sim_seconds = 1.0;
    auto sim = openSource(*parseSourceSpec("sim:nod"), o);
    REQUIRE(sim.ok());
    CHECK_THAT(sim->first_line, Contains("source: simulated head 'nod'"));
    std::vector<tracker::ImuSample> out;
    sim->source->read(0.0105, out);
    CHECK(out.size() == 10);  // 1 kHz, first sample at 1 ms, samples with t_s <= now_s
    CHECK_FALSE(sim->source->finished());
    sim->source->read(2.0, out);
    CHECK(sim->source->finished());

    auto unknown = openSource(*parseSourceSpec("sim:moonwalk"), o);
    REQUIRE_FALSE(unknown.ok());
    CHECK_THAT(unknown.error().message, Contains("look_around"));  // lists the scenarios

    auto a = openSource(*parseSourceSpec("auto"), o);
    REQUIRE(a.ok());
    // Without a Rift on the test machine, auto falls back to the simulated head and says so on its first line.
    CHECK_THAT(a->first_line, Contains("simulated head"));
    CHECK_THAT(a->first_line, Contains("no Rift"));

    auto missing = openSource(*parseSourceSpec("replay:/nonexistent/log.csv"), o);
    REQUIRE_FALSE(missing.ok());
    CHECK_THAT(missing.error().message, Contains("/nonexistent/log.csv"));
}
