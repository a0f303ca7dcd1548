// Toasts: stacked newest first, expire by time (errors later than results), fade at the end, repeats counted.
#include <catch2/catch.hpp>

#include "app/ui/toasts.hpp"

using namespace riftlab::app::ui;

TEST_CASE("toasts: push, stack, fade and expire; errors last longer", "[app][ui][toasts]") {
    Toasts t;  // info 4 s, error 10 s, fade 1 s
    t.info("saved /tmp/c.json", 0.0);
    t.error("cannot write /nope", 1.0);
    t.info("recentred", 2.0);
    REQUIRE(t.shown().size() == 3);
    CHECK(t.shown()[0].text == "recentred");  // newest first
    CHECK(t.shown()[1].kind == ToastKind::kError);
    CHECK(t.alpha(t.shown()[2], 2.9) == 1.0);
    CHECK(t.alpha(t.shown()[2], 3.5) == Approx(0.5));  // fading over the last second
    t.expire(4.0);                                     // the first result's 4 s are over
    REQUIRE(t.shown().size() == 2);
    t.expire(6.5);  // the second result too; the error stays
    REQUIRE(t.shown().size() == 1);
    CHECK(t.shown()[0].kind == ToastKind::kError);
    t.expire(10.99);
    CHECK(t.shown().size() == 1);
    t.expire(11.0);
    CHECK(t.shown().empty());
}

TEST_CASE("toasts: a repeat is counted and renewed, the stack is bounded, empty text ignored", "[app][ui][toasts]") {
    ToastTiming timing;
    timing.max_shown = 3;
    Toasts t(timing);
    t.info("", 0.0);
    CHECK(t.shown().empty());
    t.info("recentred", 0.0);
    t.info("saved", 1.0);
    t.info("recentred", 3.5);
    REQUIRE(t.shown().size() == 2);
    CHECK(t.shown()[0].text == "recentred");
    CHECK(t.shown()[0].repeats == 2);
    t.expire(5.0);  // "saved" (1 s + 4 s) gone, the renewed "recentred" kept
    REQUIRE(t.shown().size() == 1);
    for (int i = 0; i < 5; ++i) t.error("e" + std::to_string(i), 6.0);
    REQUIRE(t.shown().size() == 3);
    CHECK(t.shown()[0].text == "e4");
    CHECK(t.shown()[2].text == "e2");
}
