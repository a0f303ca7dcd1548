// app/common/sha256.*: the FIPS 180-4 / NIST example vectors, and pieces fed in any split give the same digest.
#include <catch2/catch.hpp>
#include <string>

#include "app/common/sha256.hpp"

using riftlab::app::Sha256;
using riftlab::app::sha256Hex;

TEST_CASE("sha256: NIST example vectors", "[sha256]") {
    CHECK(sha256Hex("") == "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
    CHECK(sha256Hex("abc") == "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
    CHECK(sha256Hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq") ==
          "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
    CHECK(sha256Hex(std::string(1000000, 'a')) == "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
}

TEST_CASE("sha256: the same digest whatever the pieces", "[sha256]") {
    std::string text;
    for (int i = 0; i < 300; ++i) text += static_cast<char>(i * 7 + 3);
    const std::string whole = sha256Hex(text);
    for (std::size_t step : {1u, 3u, 55u, 56u, 63u, 64u, 65u, 127u}) {
        Sha256 h;
        for (std::size_t i = 0; i < text.size(); i += step) h.update(std::string_view(text).substr(i, step));
        CHECK(h.hexDigest() == whole);
    }
}
