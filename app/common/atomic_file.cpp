#include "app/common/atomic_file.hpp"

#include <fcntl.h>
#include <limits.h>
#include <sys/file.h>
#include <sys/random.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>

namespace riftlab::app {

namespace {

namespace fs = std::filesystem;

std::string reason(int e = errno) { return std::strerror(e); }

Error ioError(const std::string& path, const std::string& what) {
    return makeError(ErrorCode::kIo, path + ": " + what);
}

// ---- the signal-cleanup table: async-signal-safe to walk (fixed slots, no allocation) ----

constexpr int kSlots = 64;
constexpr std::size_t kShownMax = 1024;
struct Slot {
    std::atomic<int> state{0};  // 0 free, 1 being filled, 2 live
    int dir_fd = -1;
    bool keep = false;  // a partial recording: kept and named, not removed
    char name[NAME_MAX + 1] = {};
    char shown[kShownMax] = {};
};
Slot g_slots[kSlots];

constexpr int kCleanupSignals[] = {SIGHUP,  SIGINT,  SIGQUIT, SIGPIPE, SIGALRM,
                                   SIGTERM, SIGUSR1, SIGUSR2, SIGXCPU, SIGXFSZ};

void writeAll(int fd, const char* s) {
    std::size_t n = std::strlen(s);
    while (n > 0) {
        const ssize_t w = ::write(fd, s, n);
        if (w <= 0) return;
        s += w;
        n -= static_cast<std::size_t>(w);
    }
}

const char* signalName(int sig) {
    switch (sig) {
        case SIGHUP:
            return "SIGHUP";
        case SIGINT:
            return "SIGINT";
        case SIGQUIT:
            return "SIGQUIT";
        case SIGPIPE:
            return "SIGPIPE";
        case SIGALRM:
            return "SIGALRM";
        case SIGTERM:
            return "SIGTERM";
        case SIGUSR1:
            return "SIGUSR1";
        case SIGUSR2:
            return "SIGUSR2";
        case SIGXCPU:
            return "SIGXCPU";
        case SIGXFSZ:
            return "SIGXFSZ";
        default:
            return "a signal";
    }
}

extern "C" void onFatalSignal(int sig) {
    const int saved = errno;
    for (Slot& s : g_slots) {
        if (s.state.load() != 2) continue;
        if (!s.keep) {
            ::unlinkat(s.dir_fd, s.name, 0);
        } else if (sig != SIGPIPE) {
            writeAll(2, "riftlab: ended by ");
            writeAll(2, signalName(sig));
            writeAll(2, ": the data so far is kept in ");
            writeAll(2, s.shown);
            writeAll(2, " (`riftlab recover ");
            writeAll(2, s.shown);
            writeAll(2, "` makes a log of it)\n");
        }
    }
    errno = saved;
    struct sigaction dfl {};
    dfl.sa_handler = SIG_DFL;
    sigemptyset(&dfl.sa_mask);
    ::sigaction(sig, &dfl, nullptr);
    ::raise(sig);  // delivered when the handler returns: the process ends by the signal, as it would have
}

int addSlot(int dir_fd, const std::string& name, const std::string& shown, bool keep) {
    installOutputSignalCleanup();
    if (name.size() > NAME_MAX) return -1;
    for (int i = 0; i < kSlots; ++i) {
        int expected = 0;
        if (!g_slots[i].state.compare_exchange_strong(expected, 1)) continue;
        Slot& s = g_slots[i];
        s.dir_fd = dir_fd;
        s.keep = keep;
        std::memcpy(s.name, name.c_str(), name.size() + 1);
        const std::size_t n = std::min(shown.size(), kShownMax - 1);
        std::memcpy(s.shown, shown.data(), n);
        s.shown[n] = '\0';
        s.state.store(2);
        return i;
    }
    return -1;  // more than kSlots outputs open at once: still written, only not cleaned on a signal
}

void dropSlot(int& slot) {
    if (slot >= 0) g_slots[slot].state.store(0);
    slot = -1;
}

// ---- names ----

}  // namespace

// `n` random characters from [0-9A-Za-z] (getrandom; the clock and the pid only when it fails).

std::string randomName(std::size_t n) {
    static const char kChars[] = "0123456789ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz";
    std::string out(n, '0');
    unsigned char bytes[32];
    if (n > sizeof bytes) n = sizeof bytes;
    if (::getrandom(bytes, n, 0) != static_cast<ssize_t>(n)) {
        static std::atomic<unsigned> counter{0};
        unsigned x = static_cast<unsigned>(::getpid()) * 2654435761u ^
                     static_cast<unsigned>(std::chrono::steady_clock::now().time_since_epoch().count()) ^ ++counter;
        for (std::size_t i = 0; i < n; ++i) {
            x = x * 1103515245u + 12345u;
            bytes[i] = static_cast<unsigned char>(x >> 16);
        }
    }
    for (std::size_t i = 0; i < n; ++i) out[i] = kChars[bytes[i] % 62];
    return out;
}

namespace {

// The temporary name for `base`: base (cut so the whole fits NAME_MAX) + ".tmp-" + 12 random characters.
std::string tempName(const std::string& base) {
    constexpr std::size_t kSuffix = 5 + 12;
    std::string head = base.substr(0, std::min(base.size(), static_cast<std::size_t>(NAME_MAX) - kSuffix));
    return head + ".tmp-" + randomName(12);
}

struct Split {
    std::string dir, base;
};
Split splitPath(const std::string& path) {
    const std::size_t slash = path.find_last_of('/');
    if (slash == std::string::npos) return {".", path};
    return {slash == 0 ? "/" : path.substr(0, slash), path.substr(slash + 1)};
}

int openDir(const std::string& dir) {
    int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (fd < 0 && errno == EACCES) fd = ::open(dir.c_str(), O_PATH | O_DIRECTORY | O_CLOEXEC);
    return fd;
}

void syncDir(int dir_fd) {
    if (dir_fd >= 0) ::fsync(dir_fd);  // best effort: an O_PATH descriptor says EBADF
}

bool writeLoop(int fd, std::string_view bytes, std::string& why) {
    const char* p = bytes.data();
    std::size_t left = bytes.size();
    while (left > 0) {
        const ssize_t n = ::write(fd, p, left);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) {
            why = n < 0 ? reason() : "nothing written";
            return false;
        }
        p += n;
        left -= static_cast<std::size_t>(n);
    }
    return true;
}

// fsync where it means something: a device, FIFO or tty says EINVAL / ENOTSUP / EROFS, which is no error here.
bool syncFile(int fd, std::string& why) {
    if (::fsync(fd) == 0) return true;
    if (errno == EINVAL || errno == ENOTSUP || errno == EROFS || errno == EBADF) return true;
    why = reason();
    return false;
}

const char* kindName(mode_t m) {
    return S_ISDIR(m)    ? "a folder"
           : S_ISCHR(m)  ? "a character device"
           : S_ISBLK(m)  ? "a block device"
           : S_ISFIFO(m) ? "a FIFO (named pipe)"
           : S_ISSOCK(m) ? "a socket"
           : S_ISLNK(m)  ? "a symbolic link"
                         : "not a regular file";
}

Expected<OutputTarget> directOrRefuse(const std::string& target, const struct stat& st, const std::string& via) {
    if (S_ISCHR(st.st_mode) || S_ISFIFO(st.st_mode)) {
        OutputTarget t;
        t.kind = OutputTarget::Kind::kDirect;
        t.path = target;
        return t;
    }
    return ioError(target, via + "is " + kindName(st.st_mode) +
                               ", not a regular file: refusing to write it (give a "
                               "file name)");
}

// The replaced file's owner (root writing a user's file; a group of our own) and mode: best effort, the mode last
// (chown clears set-id bits).
void keepOwnerAndMode(int fd, const OutputTarget& t) {
    struct stat st {};
    if (::fstat(fd, &st) == 0 && (st.st_uid != t.uid || st.st_gid != t.gid)) {
        if (::fchown(fd, t.uid, t.gid) != 0) (void)::fchown(fd, static_cast<uid_t>(-1), t.gid);
    }
    ::fchmod(fd, t.mode);
}

int openDirect(const OutputTarget& t) {
    if (t.std_fd >= 0) return ::fcntl(t.std_fd, F_DUPFD_CLOEXEC, 0);
    return ::open(t.path.c_str(), O_WRONLY | O_NOCTTY | O_CLOEXEC);
}

}  // namespace

void installOutputSignalCleanup() {
    for (int sig : kCleanupSignals) {
        struct sigaction old {};
        if (::sigaction(sig, nullptr, &old) != 0) continue;
        if (old.sa_handler != SIG_DFL || (old.sa_flags & SA_SIGINFO)) continue;  // ignored or handled: left so
        struct sigaction sa {};
        sa.sa_handler = onFatalSignal;
        sigemptyset(&sa.sa_mask);
        sa.sa_flags = 0;
        ::sigaction(sig, &sa, nullptr);
    }
}

Expected<OutputTarget> resolveOutput(const std::string& target) {
    if (target.empty()) return makeError(ErrorCode::kInvalidArgument, "an output file name is empty");
    if (target.back() == '/') return ioError(target, "ends with '/': give a file name, not a folder");
    struct stat lst {};
    if (::lstat(target.c_str(), &lst) != 0) {
        if (errno != ENOENT) return ioError(target, "cannot write it: " + reason());
        const Split s = splitPath(target);
        struct stat dst {};
        if (::stat(s.dir.c_str(), &dst) != 0)
            return ioError(target, "cannot write it: its folder " + s.dir + ": " + reason());
        if (!S_ISDIR(dst.st_mode)) return ioError(target, "cannot write it: " + s.dir + " is not a folder");
        if (s.base.size() > NAME_MAX) return ioError(target, "cannot write it: " + reason(ENAMETOOLONG));
        OutputTarget t;
        t.path = target;
        return t;
    }
    if (S_ISREG(lst.st_mode)) {
        OutputTarget t;
        t.path = target;
        t.exists = true;
        t.mode = lst.st_mode & 0777;
        t.uid = lst.st_uid;
        t.gid = lst.st_gid;
        return t;
    }
    if (!S_ISLNK(lst.st_mode)) return directOrRefuse(target, lst, "");
    // A symbolic link: written through (see the header).
    struct stat st {};
    if (::stat(target.c_str(), &st) != 0) {
        char to[PATH_MAX];
        const ssize_t n = ::readlink(target.c_str(), to, sizeof to - 1);
        const std::string dest = n > 0 ? std::string(to, static_cast<std::size_t>(n)) : std::string("?");
        if (errno == ENOENT || errno == ENOTDIR) {
            return ioError(target, "is a symbolic link to " + dest +
                                       ", which does not exist: refusing to create a file through it (give that "
                                       "name itself, or remove the link)");
        }
        return ioError(target, "is a symbolic link to " + dest + ", which cannot be written: " + reason());
    }
    // A link to this process's own stdout or stderr (/dev/stdout, /proc/self/fd/1, ... redirected to a file): written
    // there, after what the process itself wrote, as `> file` promised -- not a replaced file.
    for (int std_fd : {STDOUT_FILENO, STDERR_FILENO}) {
        struct stat fst {};
        if (::fstat(std_fd, &fst) == 0 && fst.st_dev == st.st_dev && fst.st_ino == st.st_ino) {
            OutputTarget t;
            t.kind = OutputTarget::Kind::kDirect;
            t.path = target;
            t.std_fd = std_fd;
            return t;
        }
    }
    if (!S_ISREG(st.st_mode)) return directOrRefuse(target, st, "is a symbolic link to what ");
    char* real = ::realpath(target.c_str(), nullptr);
    if (real == nullptr) return ioError(target, "is a symbolic link that cannot be resolved: " + reason());
    OutputTarget t;
    t.path = real;
    std::free(real);
    t.exists = true;
    t.mode = st.st_mode & 0777;
    t.uid = st.st_uid;
    t.gid = st.st_gid;
    return t;
}

// ---- AtomicFile ----

AtomicFile::AtomicFile(AtomicFile&& other) noexcept { *this = std::move(other); }

AtomicFile& AtomicFile::operator=(AtomicFile&& other) noexcept {
    if (this != &other) {
        discard();
        fd_ = std::exchange(other.fd_, -1);
        dir_fd_ = std::exchange(other.dir_fd_, -1);
        slot_ = std::exchange(other.slot_, -1);
        target_ = std::move(other.target_);
        final_name_ = std::move(other.final_name_);
        temp_name_ = std::move(other.temp_name_);
        other.temp_name_.clear();
    }
    return *this;
}

AtomicFile::~AtomicFile() { discard(); }

void AtomicFile::discard() {
    if (fd_ >= 0) ::close(fd_);
    fd_ = -1;
    if (!temp_name_.empty() && dir_fd_ >= 0) ::unlinkat(dir_fd_, temp_name_.c_str(), 0);
    temp_name_.clear();
    dropSlot(slot_);
    if (dir_fd_ >= 0) ::close(dir_fd_);
    dir_fd_ = -1;
}

Expected<AtomicFile> AtomicFile::create(const std::string& target) {
    Expected<OutputTarget> t = resolveOutput(target);
    if (!t) return t.error();
    AtomicFile f;
    f.target_ = target;
    if (t->kind == OutputTarget::Kind::kDirect) {
        f.fd_ = openDirect(*t);
        if (f.fd_ < 0) return ioError(target, "cannot open it for writing: " + reason());
        return f;
    }
    const Split s = splitPath(t->path);
    f.dir_fd_ = openDir(s.dir);
    if (f.dir_fd_ < 0) return ioError(target, "cannot create a file in its folder " + s.dir + ": " + reason());
    f.final_name_ = s.base;
    for (int tries = 0; tries < 100; ++tries) {
        std::string name = tempName(s.base);
        // New files: 0666 less the umask (applied by the kernel); an existing file's mode is set below.
        const int fd = ::openat(f.dir_fd_, name.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC,
                                t->exists ? 0600 : 0666);
        if (fd < 0 && errno == EEXIST) continue;
        if (fd < 0) return ioError(target, "cannot create a file in its folder " + s.dir + ": " + reason());
        f.fd_ = fd;
        f.temp_name_ = name;
        f.slot_ = addSlot(f.dir_fd_, name, s.dir + "/" + name, false);
        if (t->exists) keepOwnerAndMode(fd, *t);
        return f;
    }
    return ioError(target, "cannot create a temporary file in its folder " + s.dir + " (100 names taken)");
}

Expected<void> AtomicFile::write(std::string_view bytes) {
    if (fd_ < 0) return ioError(target_, "already closed");
    std::string why;
    if (!writeLoop(fd_, bytes, why)) {
        discard();
        return ioError(target_, "write failed: " + why);
    }
    return {};
}

Expected<void> AtomicFile::commit() {
    if (fd_ < 0) return ioError(target_, "already closed");
    std::string why;
    if (!syncFile(fd_, why)) {
        discard();
        return ioError(target_, "write failed on fsync: " + why);
    }
    const int fd = std::exchange(fd_, -1);
    if (::close(fd) != 0) {
        why = reason();
        discard();
        return ioError(target_, "write failed on close: " + why);
    }
    if (!temp_name_.empty()) {
        if (::renameat(dir_fd_, temp_name_.c_str(), dir_fd_, final_name_.c_str()) != 0) {
            why = reason();
            discard();
            return ioError(target_, "cannot replace it: " + why);
        }
        temp_name_.clear();
        syncDir(dir_fd_);
    }
    discard();
    return {};
}

Expected<void> writeFileAtomic(const std::string& path, std::string_view content) {
    Expected<AtomicFile> f = AtomicFile::create(path);
    if (!f) return f.error();
    if (auto ok = f->write(content); !ok) return ok;
    return f->commit();
}

// ---- StreamOutput ----

std::string partialPath(const std::string& target) { return target + ".partial"; }

bool isPartialOf(const std::string& target, const std::string& path) {
    const std::string partial = partialPath(target);
    if (samePath(path, partial)) return true;
    const std::size_t dot = path.rfind('.');
    if (dot == std::string::npos || dot + 1 >= path.size()) return false;
    if (path.find_first_not_of("0123456789", dot + 1) != std::string::npos) return false;
    return samePath(path.substr(0, dot), partial);
}

StreamOutput::StreamOutput(StreamOutput&& other) noexcept { *this = std::move(other); }

StreamOutput& StreamOutput::operator=(StreamOutput&& other) noexcept {
    if (this != &other) {
        release();
        fd_ = std::exchange(other.fd_, -1);
        lock_fd_ = std::exchange(other.lock_fd_, -1);
        dir_fd_ = std::exchange(other.dir_fd_, -1);
        slot_ = std::exchange(other.slot_, -1);
        direct_ = other.direct_;
        target_ = std::move(other.target_);
        path_ = std::move(other.path_);
        partial_name_ = std::move(other.partial_name_);
        final_name_ = std::move(other.final_name_);
        other.partial_name_.clear();
    }
    return *this;
}

StreamOutput::~StreamOutput() { release(); }

void StreamOutput::release() {
    if (fd_ >= 0 && !partial_name_.empty() && dir_fd_ >= 0) {
        struct stat st {};
        if (::fstat(fd_, &st) == 0 && st.st_size == 0) ::unlinkat(dir_fd_, partial_name_.c_str(), 0);  // nothing lost
    }
    partial_name_.clear();
    dropSlot(slot_);
    if (fd_ >= 0) ::close(fd_);
    if (lock_fd_ >= 0) ::close(lock_fd_);  // the lock goes with the last descriptor of its file
    if (dir_fd_ >= 0) ::close(dir_fd_);
    fd_ = lock_fd_ = dir_fd_ = -1;
}

Expected<StreamOutput> StreamOutput::open(const std::string& target) {
    Expected<OutputTarget> t = resolveOutput(target);
    if (!t) return t.error();
    StreamOutput o;
    o.target_ = target;
    if (t->kind == OutputTarget::Kind::kDirect) {
        o.direct_ = true;
        o.path_ = target;
        o.fd_ = openDirect(*t);
        if (o.fd_ < 0) return ioError(target, "cannot open it for writing: " + reason());
        return o;
    }
    const Split s = splitPath(t->path);
    o.dir_fd_ = openDir(s.dir);
    if (o.dir_fd_ < 0) return ioError(target, "cannot create a file in its folder " + s.dir + ": " + reason());
    o.final_name_ = s.base;
    // NAME.partial, NAME cut where the whole (with room for ".NNN") would pass NAME_MAX.
    constexpr std::size_t kRoom = 8 + 4;
    const std::string first =
        s.base.substr(0, std::min(s.base.size(), static_cast<std::size_t>(NAME_MAX) - kRoom)) + ".partial";
    const std::string shown_dir = t->path == target ? splitPath(target).dir : s.dir;
    const auto shown = [&](const std::string& name) { return shown_dir == "." ? name : shown_dir + "/" + name; };
    const int flags = O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC;
    int fd = ::openat(o.dir_fd_, first.c_str(), flags, 0666);
    if (fd >= 0) {
        if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
            ::close(fd);  // someone else took it between our create and our lock: theirs now
            return ioError(target, "another process is writing it (" + shown(first) + " is locked): refusing");
        }
        o.fd_ = fd;
        o.lock_fd_ = ::dup(fd);
        o.partial_name_ = first;
    } else if (errno != EEXIST) {
        return ioError(target, "cannot create " + shown(first) + ": " + reason());
    } else {
        // NAME.partial exists: a running writer's (locked), or a leftover to keep.
        const int lfd = ::openat(o.dir_fd_, first.c_str(), O_RDONLY | O_NOFOLLOW | O_NONBLOCK | O_CLOEXEC);
        if (lfd < 0) {
            return ioError(target, shown(first) + " exists and cannot be opened (" +
                                       (errno == ELOOP ? std::string("a symbolic link") : reason()) +
                                       "): refusing to write over or through it; move it away");
        }
        struct stat st {};
        if (::fstat(lfd, &st) != 0 || !S_ISREG(st.st_mode)) {
            ::close(lfd);
            return ioError(target, shown(first) + " exists and is not a regular file: refusing; move it away");
        }
        if (::flock(lfd, LOCK_EX | LOCK_NB) != 0) {
            ::close(lfd);
            return ioError(target, "another process is writing it (" + shown(first) +
                                       " is locked by a running writer): refusing, so the two never tear one file");
        }
        o.lock_fd_ = lfd;
        for (int k = 1; k < 1000 && o.fd_ < 0; ++k) {
            const std::string name = first + "." + std::to_string(k);
            fd = ::openat(o.dir_fd_, name.c_str(), flags, 0666);
            if (fd < 0 && errno == EEXIST) continue;
            if (fd < 0) return ioError(target, "cannot create " + shown(name) + ": " + reason());
            o.fd_ = fd;
            o.partial_name_ = name;
            ::flock(fd, LOCK_EX | LOCK_NB);  // new and ours: `riftlab recover` leaves it alone while we write
        }
        if (o.fd_ < 0) return ioError(target, shown(first) + ".1 to .999 all exist: recover or remove them first");
        std::cerr << "riftlab: " << shown(first) << " is left from an earlier run (" << st.st_size
                  << " bytes): kept (`riftlab recover " << shown(first) << "` makes a log of it); this run writes "
                  << shown(o.partial_name_) << "\n";
    }
    if (t->exists) keepOwnerAndMode(o.fd_, *t);
    o.path_ = shown(o.partial_name_);
    o.slot_ = addSlot(o.dir_fd_, o.partial_name_, o.path_, true);
    return o;
}

Expected<void> StreamOutput::commit() {
    if (fd_ < 0) return ioError(target_, "already closed");
    std::string why;
    const bool synced = syncFile(fd_, why);
    const bool closed = ::close(std::exchange(fd_, -1)) == 0;
    if (!closed) why = reason();
    if (!synced || !closed) {
        const std::string kept = direct_ ? "" : " (the data is in " + path_ + ")";
        partial_name_.clear();
        release();
        return ioError(target_, "write failed: " + why + kept);
    }
    if (!direct_) {
        if (::renameat(dir_fd_, partial_name_.c_str(), dir_fd_, final_name_.c_str()) != 0) {
            why = reason();
            partial_name_.clear();
            release();
            return ioError(target_, "cannot rename " + path_ + " to it: " + why + " (the data is in " + path_ + ")");
        }
        syncDir(dir_fd_);
    }
    partial_name_.clear();
    release();
    return {};
}

// ---- folders ----

Expected<std::string> makeUniqueDir(const std::string& parent, const std::string& prefix) {
    std::error_code ec;
    if (!parent.empty()) fs::create_directories(parent, ec);
    if (ec) return ioError(parent, "cannot create the folder: " + ec.message());
    const std::string base = parent.empty() ? prefix : (fs::path(parent) / prefix).string();
    for (int tries = 0; tries < 100; ++tries) {
        const std::string dir = base + randomName(6);
        if (::mkdir(dir.c_str(), 0777) == 0) return dir;
        if (errno != EEXIST) return ioError(dir, "cannot create the folder: " + reason());
    }
    return ioError(base + "XXXXXX", "cannot create the folder (100 names taken)");
}

// ---- stdout ----

int finishStdout(int rc, const char* who) {
    errno = 0;
    std::cout.flush();  // through stdout's FILE (synced with stdio): a failed write sets errno and ferror(stdout)
    bool ok = static_cast<bool>(std::cout);
    int e = errno;
    if (std::fflush(stdout) != 0 || std::ferror(stdout)) {
        ok = false;
        if (e == 0) e = errno;
    }
    if (ok && ::close(STDOUT_FILENO) != 0 && errno != EBADF) {
        ok = false;
        e = errno;
    }
    if (ok) return rc;
    // The failure was in an earlier write (its errno since overwritten): one byte more tells the reason.
    if (e == 0 && ::write(STDOUT_FILENO, "\n", 1) < 0) e = errno;
    std::cerr << who << ": writing the standard output failed: " << (e != 0 ? reason(e) : std::string("I/O error"))
              << "\n";
    return rc != 0 ? rc : 1;
}

// ---- inputs ----

Expected<void> checkInputFile(const std::string& path, std::string_view what, std::uintmax_t max_bytes) {
    struct stat st {};
    if (::stat(path.c_str(), &st) != 0) {
        if (errno == ENOENT) return makeError(ErrorCode::kNotFound, path + ": " + std::string(what) + " not found");
        return makeError(ErrorCode::kIo, path + ": cannot read the " + std::string(what) + ": " + reason());
    }
    if (!S_ISREG(st.st_mode)) {
        return makeError(ErrorCode::kUnsupported, path + ": is " + std::string(kindName(st.st_mode)) +
                                                      ", not a regular file (the " + std::string(what) +
                                                      " must be a regular file)");
    }
    if (max_bytes > 0 && static_cast<std::uintmax_t>(st.st_size) > max_bytes) {
        return makeError(ErrorCode::kUnsupported, path + ": the " + std::string(what) + " is " +
                                                      std::to_string(st.st_size) + " bytes, over the limit of " +
                                                      std::to_string(max_bytes) + " bytes");
    }
    return {};
}

Expected<std::string> readInputFile(const std::string& path, std::string_view what, std::uintmax_t max_bytes) {
    if (auto ok = checkInputFile(path, what, max_bytes); !ok) return ok.error();
    std::ifstream in(path, std::ios::binary);
    if (!in) return makeError(ErrorCode::kIo, path + ": cannot open the " + std::string(what) + ": " + reason());
    std::string text;
    char buf[65536];
    while (in.read(buf, sizeof buf) || in.gcount() > 0) {
        text.append(buf, static_cast<std::size_t>(in.gcount()));
        if (max_bytes > 0 && text.size() > max_bytes) {
            return makeError(ErrorCode::kUnsupported, path + ": the " + std::string(what) + " grew over the limit of " +
                                                          std::to_string(max_bytes) + " bytes while being read");
        }
    }
    if (in.bad()) return makeError(ErrorCode::kIo, path + ": read failed: " + reason());
    return text;
}

bool samePath(const std::string& a, const std::string& b) {
    std::error_code ea, eb;
    const fs::path pa = fs::weakly_canonical(fs::absolute(a, ea), ea);
    const fs::path pb = fs::weakly_canonical(fs::absolute(b, eb), eb);
    if (ea || eb) return a == b;
    return pa == pb;
}

Expected<void> replaceFileName(const std::string& path, std::string_view content) {
    const std::filesystem::path p(path);
    const std::string dir = p.has_parent_path() ? p.parent_path().string() : std::string(".");
    const std::string name = p.filename().string();
    const auto fail = [&](const std::string& what) {
        return makeError(ErrorCode::kIo, what + " " + path + ": " + std::strerror(errno));
    };
    const int dfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (dfd < 0) return fail("cannot open the folder of");
    const std::string tmp = name.substr(0, 200) + ".tmp-" + randomName(12);  // within NAME_MAX
    const int fd = ::openat(dfd, tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0666);
    if (fd < 0) {
        const Error e = fail("cannot create a file for");
        ::close(dfd);
        return e;
    }
    int slot = addSlot(dfd, tmp, dir + "/" + tmp, false);  // removed if a signal ends the process meanwhile
    std::size_t done = 0;
    while (done < content.size()) {
        const ssize_t n = ::write(fd, content.data() + done, content.size() - done);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) break;
        done += static_cast<std::size_t>(n);
    }
    const bool written = done == content.size() && ::fsync(fd) == 0;
    const bool closed = ::close(fd) == 0;
    if (!written || !closed || ::renameat(dfd, tmp.c_str(), dfd, name.c_str()) != 0) {
        const Error e = fail("cannot write");
        ::unlinkat(dfd, tmp.c_str(), 0);
        dropSlot(slot);
        ::close(dfd);
        return e;
    }
    dropSlot(slot);
    ::fsync(dfd);
    ::close(dfd);
    return {};
}

}  // namespace riftlab::app
