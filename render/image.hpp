// RGB images read back from GL and written as PNG (stb_image_write), for `riftlab render --out` and the golden
// tests. Rows top to bottom (file order), 8 bits per channel.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "base/expected.hpp"
#include "render/gl.hpp"

namespace riftlab::render {

struct Image {
    int width = 0;
    int height = 0;
    std::vector<std::uint8_t> rgb;  // width * height * 3, top row first
    std::uint8_t* pixel(int x, int y) { return &rgb[(static_cast<size_t>(y) * width + x) * 3]; }
    const std::uint8_t* pixel(int x, int y) const { return &rgb[(static_cast<size_t>(y) * width + x) * 3]; }
};

// Reads the colour attachment 0 of `framebuffer` (0: the default one) and flips it to top-first rows.
Image readPixels(GLuint framebuffer, int width, int height);

// Errors: kIo (cannot write), kNotFound / kParse (cannot read or decode).
Expected<void> writePng(const std::string& path, const Image& image);
Expected<Image> readPng(const std::string& path);

}  // namespace riftlab::render
