#include "app/demo/demo_output.hpp"

#include <cctype>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <system_error>
#include <vector>

#include "app/common/atomic_file.hpp"

namespace riftlab::app {

namespace {

namespace fs = std::filesystem;

// frame_NNNN.png (4 or more digits), the names the demo writes.
bool isFrameFile(const std::string& name) {
    constexpr std::string_view prefix = "frame_", suffix = ".png";
    if (name.size() < prefix.size() + 4 + suffix.size()) return false;
    if (name.compare(0, prefix.size(), prefix) != 0) return false;
    if (name.compare(name.size() - suffix.size(), suffix.size(), suffix) != 0) return false;
    for (size_t i = prefix.size(); i < name.size() - suffix.size(); ++i) {
        if (!std::isdigit(static_cast<unsigned char>(name[i]))) return false;
    }
    return true;
}

bool isRiftlabFolder(const fs::path& dir) {
    std::error_code ec;
    if (fs::exists(dir / kDemoOutMarker, ec)) return true;
    std::ifstream csv(dir / "frames.csv");
    std::string header;
    return std::getline(csv, header) && header.rfind("frame,t_s,newest_sample_t_s,", 0) == 0;
}

}  // namespace

std::string defaultDemoOutDir(std::chrono::system_clock::time_point now) {
    const std::time_t t = std::chrono::system_clock::to_time_t(now);
    std::tm local{};
    localtime_r(&t, &local);
    char stamp[32];
    std::strftime(stamp, sizeof(stamp), "%Y%m%d-%H%M%S", &local);
    // A random suffix (issue 27 item 12): two demos started in the same second never share a folder, and no one
    // can plant the folder in advance.
    const fs::path base = fs::path(kDemoOutParent) / (std::string(stamp) + "-");
    std::error_code ec;
    fs::path dir;
    do {
        dir = base.string() + randomName(6);
    } while (fs::exists(fs::symlink_status(dir, ec)));
    return dir.string();
}

Expected<int> prepareDemoOutDir(const std::string& dir) {
    std::error_code ec;
    fs::create_directories(dir, ec);
    if (ec) return makeError(ErrorCode::kIo, "cannot create the output folder " + dir + ": " + ec.message());
    // A link planted at DIR/.riftlab-demo: the primitive would write through it to the file it names (issue 27 item
    // 2), so it is refused before anything in DIR is touched.
    const std::string marker = (fs::path(dir) / kDemoOutMarker).string();
    if (fs::is_symlink(fs::symlink_status(marker, ec))) {
        return makeError(ErrorCode::kIo,
                         marker + " is a symbolic link (to " + fs::read_symlink(marker, ec).string() +
                             "): refusing to write through it; remove it or choose another --out folder");
    }
    std::vector<fs::path> frames;
    for (const fs::directory_entry& e : fs::directory_iterator(dir, ec)) {
        if (e.is_regular_file(ec) && isFrameFile(e.path().filename().string())) frames.push_back(e.path());
    }
    if (ec) return makeError(ErrorCode::kIo, "cannot list the output folder " + dir + ": " + ec.message());
    if (!frames.empty() && !isRiftlabFolder(dir)) {
        return makeError(ErrorCode::kInvalidArgument,
                         dir + " already holds frame_NNNN.png files that riftlab did not write there (no " +
                             kDemoOutMarker + ", no riftlab frames.csv); choose another --out folder");
    }
    for (const fs::path& f : frames) {
        if (!fs::remove(f, ec) || ec) {
            return makeError(ErrorCode::kIo, "cannot remove the earlier run's " + f.string() + ": " + ec.message());
        }
    }
    fs::remove(fs::path(dir) / "frames.csv", ec);
    // The marker's name is replaced, never followed: a link swapped in after the check above is replaced, not
    // written through.
    if (auto ok = replaceFileName(
            marker, "riftlab output folder: frame_NNNN.png and frames.csv here are replaced by the next run\n");
        !ok) {
        return ok.error();
    }
    return static_cast<int>(frames.size());
}

}  // namespace riftlab::app
