// Can this user open the DK1? `riftlab info` names every hidraw node of a 2833:0001 device and whether it opens, and
// why not: permission denied (the udev step), busy (another program holds it), gone; with no such device on the bus
// it says so. Through the HidApi table (tracker/hid/hid_api.hpp), so the same code runs on libhidapi-hidraw and on the
// emulated hidapi (tests). Also the app's udev help, which names the rule riftlab installs (RIFTLAB_UDEV_RULE).
#pragma once

#include <string>
#include <vector>

#include "base/expected.hpp"
#include "tracker/hid/hid_api.hpp"

namespace riftlab::app {

// The installed rule's file name ("70-riftlab-dk1.rules"; CMake's RIFTLAB_UDEV_RULE).
const char* udevRuleName();

// How to give the user access: the rule, where the package or `cmake --install` put it, the commands to install it
// by hand, the plugdev fallback (and what to do on Fedora and Arch, which have no plugdev group) and how to check.
std::string udevAccessHelp();

// A permission-denied error of the device code (Dk1Device::open) with the app's udev help (the installed rule's
// name, plugdev, other distributions) in place of the device code's shorter one; any other error unchanged.
Error withUdevAccessHelp(Error e);

enum class NodeAccess { kOpens, kPermissionDenied, kBusy, kGone, kOther };

struct Dk1Node {
    std::string path;  // "/dev/hidraw3" (hidraw backend) or "emulated:dk1"
    std::string manufacturer;
    std::string product;
    std::string serial;
    bool oculus = false;  // manufacturer "Oculus VR, Inc." (the one riftlab opens; look-alikes share 2833:0001)
    NodeAccess access = NodeAccess::kOther;
    std::string why;        // hidapi's error text when it did not open
    std::string node_mode;  // "crw-rw---- root plugdev" for a /dev node riftlab can stat, "" otherwise
};

// Every 2833:0001 interface hidapi lists, each opened (and closed at once) to see whether this user can. Call it
// while nothing else holds the device (before riftlab opens it itself).
std::vector<Dk1Node> probeDk1Nodes(const tracker::hid::HidApi& api);

// One line per node ("hidraw node:        /dev/hidraw3 (Oculus VR, Inc. Tracker DK, serial X): opens (read/write)"),
// followed for a refused one by what to do; with no node, a line saying no DK1 is on the bus and what to check.
std::string describeDk1Nodes(const std::vector<Dk1Node>& nodes, const std::string& backend);

}  // namespace riftlab::app
