// Fuzz harness of the JSON config reader (app/config): parse any text; what parses must round-trip.
#include <string>
#include <string_view>

#include "app/config/config.hpp"
#include "tests/fuzz/fuzz_targets.hpp"

namespace riftlab::fuzz {

int fuzzConfig(const std::uint8_t* data, std::size_t size) {
    const std::string_view text(reinterpret_cast<const char*>(data), size);
    const auto config = app::parseConfig(text, "fuzz");
    if (!config.ok()) {
        fuzzCheck(!config.error().message.empty(), "a config error without a message");
        return 0;
    }
    // Every accepted config is valid, so its serialization must parse again and give the same text.
    const std::string once = app::serializeConfig(*config);
    const auto again = app::parseConfig(once, "fuzz-roundtrip");
    fuzzCheck(again.ok(), "a serialized config does not parse back");
    fuzzCheck(app::serializeConfig(*again) == once, "a config does not round-trip through its serialization");
    return 0;
}

}  // namespace riftlab::fuzz
