#include "app/sources/dk1_access.hpp"

#include <grp.h>
#include <pwd.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>

#include "tracker/dk1/dk1_protocol.hpp"
#include "tracker/hid/dk1_device.hpp"

#ifndef RIFTLAB_UDEV_RULE
#error "RIFTLAB_UDEV_RULE (the udev rule's file name) is set by CMake"
#endif

namespace riftlab::app {

namespace {

// "crw-rw---- root plugdev" for a node that can be stat'ed; "" otherwise.
std::string nodeMode(const std::string& path, gid_t* group_out) {
    struct stat st {};
    if (path.empty() || path[0] != '/' || ::stat(path.c_str(), &st) != 0) return "";
    std::string m = S_ISCHR(st.st_mode) ? "c" : S_ISDIR(st.st_mode) ? "d" : "-";
    const char* rwx = "rwxrwxrwx";
    for (int i = 0; i < 9; ++i) m += (st.st_mode & (0400 >> i)) ? rwx[i] : '-';
    const passwd* pw = ::getpwuid(st.st_uid);
    const group* gr = ::getgrgid(st.st_gid);
    m += " " + (pw ? std::string(pw->pw_name) : std::to_string(st.st_uid));
    m += " " + (gr ? std::string(gr->gr_name) : std::to_string(st.st_gid));
    if (group_out) *group_out = st.st_gid;
    return m;
}

bool inGroup(gid_t g) {
    if (::getegid() == g) return true;
    std::vector<gid_t> groups(static_cast<std::size_t>(std::max(0, ::getgroups(0, nullptr))));
    const int n = ::getgroups(static_cast<int>(groups.size()), groups.data());
    return n > 0 && std::find(groups.begin(), groups.begin() + n, g) != groups.begin() + n;
}

const char* accessText(NodeAccess a) {
    switch (a) {
        case NodeAccess::kOpens:
            return "opens (read/write)";
        case NodeAccess::kPermissionDenied:
            return "permission denied";
        case NodeAccess::kBusy:
            return "busy";
        case NodeAccess::kGone:
            return "gone (unplugged while probed)";
        case NodeAccess::kOther:
            break;
    }
    return "does not open";
}

}  // namespace

const char* udevRuleName() { return RIFTLAB_UDEV_RULE; }

std::string udevAccessHelp() {
    const std::string rule = udevRuleName();
    return "riftlab needs read/write access to the DK1's hidraw node. The udev rule " + rule +
           " gives it to the user at the seat (TAG+=\"uaccess\") and to the plugdev group. The Debian package "
           "installs it as /usr/lib/udev/rules.d/" +
           rule +
           " (cmake --install: <prefix>/lib/udev/rules.d/; udev reads /usr/lib and /usr/local/lib). By hand:\n"
           "    sudo cp assets/udev/" +
           rule +
           " /etc/udev/rules.d/\n"
           "    sudo udevadm control --reload-rules && sudo udevadm trigger --subsystem-match=hidraw\n"
           "then unplug and replug the DK1. An older copy named 90-riftlab-dk1.rules (its uaccess tag is never "
           "applied: systemd does that in 73-seat-late.rules) can be removed. Not at a seat (ssh): be in group "
           "plugdev (sudo usermod -aG plugdev $USER, log in again); Fedora and Arch have no plugdev group: create it "
           "(sudo groupadd --system plugdev) or change GROUP in the rule to one you are in. Check with `riftlab info` "
           "(it names the hidraw node and whether it opens) or `getfacl /dev/hidrawN` (your user listed).";
}

Error withUdevAccessHelp(Error e) {
    if (e.code != ErrorCode::kPermissionDenied) return e;
    const std::string old = tracker::hid::udevHelp();
    if (e.message.size() >= old.size() && e.message.compare(e.message.size() - old.size(), old.size(), old) == 0) {
        e.message.erase(e.message.size() - old.size());
    } else if (!e.message.empty() && e.message.back() != '\n') {
        e.message += "\n";
    }
    e.message += udevAccessHelp();
    return e;
}

std::vector<Dk1Node> probeDk1Nodes(const tracker::hid::HidApi& api) {
    std::vector<Dk1Node> nodes;
    if (api.init() != 0) return nodes;
    hid_device_info* list = api.enumerate(tracker::dk1::kVendorId, tracker::dk1::kProductId);
    for (hid_device_info* d = list; d; d = d->next) {
        Dk1Node n;
        n.path = d->path ? d->path : "";
        n.manufacturer = tracker::hid::narrowHidString(d->manufacturer_string);
        n.product = tracker::hid::narrowHidString(d->product_string);
        n.serial = tracker::hid::narrowHidString(d->serial_number);
        n.oculus = n.manufacturer == tracker::dk1::kManufacturer;
        nodes.push_back(std::move(n));
    }
    api.free_enumeration(list);
    for (Dk1Node& n : nodes) {
        gid_t group = 0;
        n.node_mode = nodeMode(n.path, &group);
        errno = 0;
        if (hid_device* h = api.open_path(n.path.c_str())) {
            api.close(h);
            n.access = NodeAccess::kOpens;
            continue;
        }
        const int err = errno;
        n.why = tracker::hid::narrowHidString(api.error(nullptr));
        switch (tracker::hid::classifyOpenFailure(n.why, err, n.path)) {  // as Dk1Device::open classifies it
            case tracker::hid::OpenFailure::kPermissionDenied:
                n.access = NodeAccess::kPermissionDenied;
                break;
            case tracker::hid::OpenFailure::kBusy:
                n.access = NodeAccess::kBusy;
                break;
            case tracker::hid::OpenFailure::kGone:
                n.access = NodeAccess::kGone;
                break;
            case tracker::hid::OpenFailure::kOther:
                n.access = NodeAccess::kOther;
                break;
        }
        if (n.access == NodeAccess::kPermissionDenied && !n.node_mode.empty()) {
            n.node_mode += inGroup(group) ? " (you are in its group: log in again if you were added since)"
                                          : " (you are not in its group)";
        }
    }
    return nodes;
}

std::string describeDk1Nodes(const std::vector<Dk1Node>& nodes, const std::string& backend) {
    std::string out;
    if (nodes.empty()) {
        return "hidraw node:        none: no DK1 on the USB bus (" + backend +
               " lists no 2833:0001 device). Check the USB cable and the control box's power (`lsusb` should list "
               "2833:0001); without a headset, use --source emulator.\n";
    }
    bool denied = false;
    for (const Dk1Node& n : nodes) {
        out += "hidraw node:        " + n.path + " (" + (n.manufacturer.empty() ? "?" : n.manufacturer) + " " +
               n.product + (n.serial.empty() ? "" : ", serial " + n.serial) + ")" +
               (n.oculus ? "" : " [not made by Oculus VR: riftlab skips it]") + ": " + accessText(n.access);
        if (n.access != NodeAccess::kOpens && !n.why.empty()) out += " (" + n.why + ")";
        out += "\n";
        if (!n.node_mode.empty() && n.access != NodeAccess::kOpens)
            out += "                    node " + n.node_mode + "\n";
        if (n.access == NodeAccess::kBusy) {
            out +=
                "                    another program holds it (another riftlab, an OpenHMD or Monado app, "
                "SteamVR): close it and try again\n";
        }
        denied = denied || n.access == NodeAccess::kPermissionDenied;
    }
    if (denied) out += udevAccessHelp() + "\n";
    return out;
}

}  // namespace riftlab::app
