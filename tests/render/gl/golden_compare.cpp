// riftlab_golden_compare ACTUAL.png GOLDEN.png [DIFF.png]: compares two PNGs as the golden tests do (max and mean
// per-channel delta within kGoldenMaxDelta / kGoldenMeanDelta, image_compare.hpp), prints the figures, and exits 0
// when they match, 1 when not (writing |a - b| x4 to DIFF.png when given), 2 on usage or unreadable files.
#include <cstdio>

#include "image_compare.hpp"
#include "render/image.hpp"

int main(int argc, char** argv) {
    using namespace riftlab;
    if (argc != 3 && argc != 4) {
        std::fprintf(stderr, "usage: riftlab_golden_compare ACTUAL.png GOLDEN.png [DIFF.png]\n");
        return 2;
    }
    auto actual = render::readPng(argv[1]);
    auto golden = render::readPng(argv[2]);
    for (const auto* img : {&actual, &golden}) {
        if (!img->ok()) {
            std::fprintf(stderr, "riftlab_golden_compare: %s\n", img->error().message.c_str());
            return 2;
        }
    }
    const test::ImageDelta d = test::compareImages(*actual, *golden);
    if (!d.same_size) {
        std::printf("size: %dx%d vs golden %dx%d: FAIL\n", actual->width, actual->height, golden->width,
                    golden->height);
        return 1;
    }
    const bool pass = d.max_delta <= test::kGoldenMaxDelta && d.mean_delta <= test::kGoldenMeanDelta;
    std::printf("max_delta=%d (limit %d) mean_delta=%.4f (limit %.1f) %dx%d: %s\n", d.max_delta, test::kGoldenMaxDelta,
                d.mean_delta, test::kGoldenMeanDelta, actual->width, actual->height, pass ? "match" : "FAIL");
    if (!pass && argc == 4) (void)render::writePng(argv[3], d.diff);
    return pass ? 0 : 1;
}
