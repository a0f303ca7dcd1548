// The application's one rule for files (docs/reliability.md, "Outputs"). Every writer goes through this header.
//
// Outputs (AtomicFile, writeFileAtomic): what the target path is decides how it is written (resolveOutput):
// - missing, or a regular file: the bytes go to a temporary file created in the target's folder with
//   O_CREAT|O_EXCL|O_NOFOLLOW under a random name (NAME.tmp-XXXXXXXXXXXX, NAME shortened so the temporary name fits
//   NAME_MAX: every legal target name can be written), every write checked, fsync'd, closed (checked) and renamed
//   over the target: an existing file is replaced only by a complete new one. An existing file's mode is kept; a new
//   file gets 0666 less the umask.
// - a symbolic link: written through. A link to a regular file replaces that file as above (the link itself is kept);
//   a link to a device, FIFO or this process's own stdout / stderr (/dev/stdout, even when redirected to a file) is
//   written directly (for stdout: after what riftlab printed, in order); a dangling link, or one to a folder,
//   is refused (kIo) -- a link is never replaced by a regular file and never makes a new file appear elsewhere.
// - a character device or FIFO (/dev/null, /dev/stdout, a pipe): opened for writing (never created, never renamed
//   over) and written directly; a failed write or close is an error as for files. A block device, a folder or a
//   socket are refused.
// The temporary file is removed when the writer is destroyed uncommitted and when a signal that ends the process
// arrives (SIGHUP, SIGINT, SIGQUIT, SIGPIPE, SIGALRM, SIGTERM, SIGUSR1/2, SIGXCPU, SIGXFSZ; only SIGKILL leaves
// one).
//
// Recordings (StreamOutput): streamed into NAME.partial, created with O_EXCL|O_NOFOLLOW and held under an exclusive
// flock() while written, renamed over NAME when done. A NAME.partial left by an earlier run (not locked: its writer
// is gone) is never overwritten: the run writes NAME.partial.1 (.2, ...) instead and says so; `riftlab recover
// NAME.partial` makes a log of a leftover. A NAME.partial that is locked belongs to a running writer of the same
// NAME: the second writer is refused (kIo) before it writes anything, so two writers never tear one file. On a
// signal that ends the process the partial is kept and named on stderr.
//
// Output folders (makeUniqueDir): created with mkdir under a random name (mkdtemp-style), never a predictable one.
//
// Inputs: regular files only (directories, devices and FIFOs are refused by name), with a size limit where the
// reader holds the whole file in memory.
#pragma once

#include <sys/types.h>

#include <cstdint>
#include <string>
#include <string_view>

#include "base/expected.hpp"

namespace riftlab::app {

// How an output path is written (see above).
struct OutputTarget {
    enum class Kind { kReplace, kDirect };
    Kind kind = Kind::kReplace;
    std::string path;     // the file replaced (through links: the regular file the link names) or opened directly
    bool exists = false;  // kReplace: the file exists (its mode is kept)
    mode_t mode = 0;      // kReplace and exists: its permission bits (0777; set-id bits are not carried over)
    uid_t uid = 0;        // kReplace and exists: its owner and group (kept where this process may set them)
    gid_t gid = 0;
    // kDirect through a link to this process's stdout (1) or stderr (2): written there.
    int std_fd = -1;
};
// What writing `target` means, or kIo / kInvalidArgument naming the target and the reason.
Expected<OutputTarget> resolveOutput(const std::string& target);

// A file being written: the bytes go to a temporary file next to the target until commit() (or straight to a
// device / FIFO).
class AtomicFile {
public:
    // Creates the temporary file (the target's folder must exist). kIo naming the target when it cannot.
    static Expected<AtomicFile> create(const std::string& target);
    AtomicFile(AtomicFile&& other) noexcept;
    AtomicFile& operator=(AtomicFile&& other) noexcept;
    AtomicFile(const AtomicFile&) = delete;
    AtomicFile& operator=(const AtomicFile&) = delete;
    ~AtomicFile();  // not committed: the temporary file is removed, the target left as it was

    Expected<void> write(std::string_view bytes);  // every byte or kIo with the reason (e.g. no space left)
    Expected<void> commit();                       // fsync, close (checked) and rename over the target
    const std::string& target() const { return target_; }

private:
    AtomicFile() = default;
    void discard();
    int fd_ = -1;
    int dir_fd_ = -1;  // the folder the temporary file is in (kReplace)
    int slot_ = -1;    // its entry in the signal-cleanup table
    std::string target_;
    std::string final_name_;  // the name replaced in dir_fd_
    std::string temp_name_;   // the temporary file's name in dir_fd_ ("" when written directly)
};

// The whole content in one go, through AtomicFile.
Expected<void> writeFileAtomic(const std::string& path, std::string_view content);

// For riftlab's own names inside an output folder (the demo's marker and frame_NNNN.png): `content` into a new file
// of a random name beside `path` (O_EXCL | O_NOFOLLOW, 0666 less the umask), fsync, renamed over `path`. The name is
// replaced whatever is there -- a link planted there, even after any check, is replaced, never followed -- so no file
// outside the folder can be written through it. kIo naming the file.
Expected<void> replaceFileName(const std::string& path, std::string_view content);

// A recording streamed into NAME.partial (see above) and renamed over NAME by commit().
class StreamOutput {
public:
    // Claims NAME (the lock) and creates the partial file. A leftover NAME.partial: a note on stderr and the next free
    // NAME.partial.N. kIo when another writer holds NAME, when NAME.partial is a link or not a regular file, or when
    // no file can be created. A device or FIFO target is written directly (no partial).
    static Expected<StreamOutput> open(const std::string& target);
    StreamOutput(StreamOutput&& other) noexcept;
    StreamOutput& operator=(StreamOutput&& other) noexcept;
    StreamOutput(const StreamOutput&) = delete;
    StreamOutput& operator=(const StreamOutput&) = delete;
    ~StreamOutput();  // not committed: the partial file is kept (removed only when empty), the lock released

    int fd() const { return fd_; }                     // where the writer writes (it may dup() it)
    const std::string& path() const { return path_; }  // the partial file (or the device)
    const std::string& target() const { return target_; }
    Expected<void> commit();  // fsync and rename the partial over the target (kIo naming both; the data stays)

    StreamOutput() = default;  // not open

private:
    void release();
    int fd_ = -1;
    int lock_fd_ = -1;  // holds the flock on NAME.partial (the file written, or a leftover's)
    int dir_fd_ = -1;
    int slot_ = -1;
    bool direct_ = false;
    std::string target_, path_, partial_name_, final_name_;
};

// A new folder parent/prefix + random suffix, created with mkdir (0777 less the umask; mkdtemp-style: never a
// name that existed). `parent` is created when missing. The folder's path, or kIo.
Expected<std::string> makeUniqueDir(const std::string& parent, const std::string& prefix);

// `n` random characters from [0-9A-Za-z] (getrandom), for names no one can guess.
std::string randomName(std::size_t n);

// Where a streamed recording of `target` is first tried: target + ".partial".
std::string partialPath(const std::string& target);
// `path` is one of the files a recording of `target` streams into: target.partial or target.partial.N.
bool isPartialOf(const std::string& target, const std::string& path);

// Refuses what is not a regular file (naming a directory, device, FIFO or socket) and files over max_bytes (0: no
// limit). kNotFound when missing. `what` names the file's role in the message ("config file", "raw report file").
Expected<void> checkInputFile(const std::string& path, std::string_view what, std::uintmax_t max_bytes = 0);
// checkInputFile, then the whole content (read with its size checked again, so a file that grows is refused too).
Expected<std::string> readInputFile(const std::string& path, std::string_view what, std::uintmax_t max_bytes);

// Two paths naming the same file (after resolving links and ".."), whether or not they exist yet.
bool samePath(const std::string& a, const std::string& b);

// The exit code once stdout is flushed and closed: rc, or 1 (when rc is 0) with "WHO: writing the standard output
// failed: REASON" on stderr when a write or the close failed (a full disk, /dev/full, a closed pipe).
int finishStdout(int rc, const char* who);

// Installs the handlers that remove temporary files on a signal that ends the process (main() and every output
// created call it; a signal already ignored or handled -- e.g. by installInterruptHandlers -- is left alone).
void installOutputSignalCleanup();

}  // namespace riftlab::app
