// A small text input of the renderer (a shader, the scene file) read whole: regular files only (a folder, device or
// FIFO is refused by name: `--scene DIR`, `/dev/zero`), at most `max_bytes` (checked before reading and while
// reading, so a file that grows is refused too). Issue 27 item 9.
#pragma once

#include <sys/stat.h>

#include <cerrno>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <string>

#include "base/expected.hpp"

namespace riftlab::render {

inline constexpr std::uintmax_t kMaxTextInputBytes = std::uintmax_t{1} << 20;  // 1 MiB: a shader or a scene

inline Expected<std::string> readTextInput(const std::string& path, const std::string& what,
                                           std::uintmax_t max_bytes = kMaxTextInputBytes) {
    struct stat st {};
    if (::stat(path.c_str(), &st) != 0) {
        return makeError(errno == ENOENT ? ErrorCode::kNotFound : ErrorCode::kIo,
                         path + ": cannot open the " + what + ": " + std::strerror(errno));
    }
    if (!S_ISREG(st.st_mode)) {
        const char* kind = S_ISDIR(st.st_mode) ? "a folder" : S_ISFIFO(st.st_mode) ? "a FIFO" : "a device or socket";
        return makeError(ErrorCode::kUnsupported,
                         path + ": is " + std::string(kind) + ", not a regular file (the " + what + " must be one)");
    }
    if (static_cast<std::uintmax_t>(st.st_size) > max_bytes) {
        return makeError(ErrorCode::kUnsupported, path + ": the " + what + " is " + std::to_string(st.st_size) +
                                                      " bytes, over the limit of " + std::to_string(max_bytes));
    }
    std::ifstream in(path, std::ios::binary);
    if (!in) return makeError(ErrorCode::kNotFound, path + ": cannot open the " + what + ": " + std::strerror(errno));
    std::string text;
    char buf[65536];
    while (in.read(buf, sizeof buf) || in.gcount() > 0) {
        text.append(buf, static_cast<std::size_t>(in.gcount()));
        if (text.size() > max_bytes) {
            return makeError(ErrorCode::kUnsupported, path + ": the " + what + " grew over the limit of " +
                                                          std::to_string(max_bytes) + " bytes while being read");
        }
    }
    if (in.bad()) return makeError(ErrorCode::kIo, path + ": read failed: " + std::strerror(errno));
    return text;
}

}  // namespace riftlab::render
