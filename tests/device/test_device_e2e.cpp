#include <catch2/catch.hpp>
TEST_CASE("placeholder e2e", "[device]") {}
