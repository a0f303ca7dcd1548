// SHA-256 (FIPS 180-4) of bytes and of files, for the provenance of evaluation results (issue 29, point 3): no
// library riftlab links provides it (zlib and libdeflate have only CRC-32 / Adler-32). Checked against the NIST
// example vectors in tests/app/common/test_sha256.cpp.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <string_view>

#include "base/expected.hpp"

namespace riftlab::app {

class Sha256 {
public:
    Sha256();
    void update(std::string_view bytes);
    std::array<std::uint8_t, 32> digest();  // finishes: call once
    std::string hexDigest();                // 64 lower-case hex digits; finishes

private:
    void block(const std::uint8_t* p);
    std::array<std::uint32_t, 8> h_{};
    std::array<std::uint8_t, 64> buf_{};
    std::size_t buf_len_ = 0;
    std::uint64_t total_ = 0;
};

std::string sha256Hex(std::string_view bytes);
// The file's SHA-256 (hex) and size in bytes, read in 1 MiB pieces. kNotFound / kIo naming the path.
struct FileDigest {
    std::string sha256;
    std::uintmax_t size_bytes = 0;
};
Expected<FileDigest> sha256File(const std::string& path);

}  // namespace riftlab::app
