// libFuzzer entry point, compiled once per fuzz target with RIFTLAB_FUZZ_ENTRY naming its harness.
#include "tests/fuzz/fuzz_targets.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    return riftlab::fuzz::RIFTLAB_FUZZ_ENTRY(data, size);
}
