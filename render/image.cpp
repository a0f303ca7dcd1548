#include "render/image.hpp"

#include <stb_image.h>
#include <stb_image_write.h>

#include <cstring>

namespace riftlab::render {

Image readPixels(GLuint framebuffer, int width, int height) {
    Image img;
    img.width = width;
    img.height = height;
    std::vector<std::uint8_t> rgba(static_cast<size_t>(width) * height * 4);
    glBindFramebuffer(GL_READ_FRAMEBUFFER, framebuffer);
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glReadPixels(0, 0, width, height, GL_RGBA, GL_UNSIGNED_BYTE, rgba.data());
    glBindFramebuffer(GL_READ_FRAMEBUFFER, 0);
    img.rgb.resize(static_cast<size_t>(width) * height * 3);
    for (int y = 0; y < height; ++y) {
        const std::uint8_t* src =
            &rgba[static_cast<size_t>(height - 1 - y) * width * 4];  // GL rows start at the bottom
        std::uint8_t* dst = img.pixel(0, y);
        for (int x = 0; x < width; ++x) {
            dst[3 * x + 0] = src[4 * x + 0];
            dst[3 * x + 1] = src[4 * x + 1];
            dst[3 * x + 2] = src[4 * x + 2];
        }
    }
    return img;
}

Expected<void> writePng(const std::string& path, const Image& image) {
    if (image.width <= 0 || image.height <= 0 ||
        image.rgb.size() != static_cast<size_t>(image.width) * image.height * 3) {
        return makeError(ErrorCode::kInvalidArgument, path + ": image to write is empty or malformed");
    }
    if (stbi_write_png(path.c_str(), image.width, image.height, 3, image.rgb.data(), image.width * 3) == 0) {
        return makeError(ErrorCode::kIo, path + ": cannot write PNG (does the folder exist?)");
    }
    return {};
}

Expected<Image> readPng(const std::string& path) {
    int w = 0, h = 0, n = 0;
    unsigned char* data = stbi_load(path.c_str(), &w, &h, &n, 3);
    if (data == nullptr) {
        const char* why = stbi_failure_reason();
        return makeError(ErrorCode::kNotFound, path + ": cannot read PNG (" + std::string(why ? why : "?") + ")");
    }
    Image img;
    img.width = w;
    img.height = h;
    img.rgb.assign(data, data + static_cast<size_t>(w) * h * 3);
    stbi_image_free(data);
    return img;
}

}  // namespace riftlab::render
