// tframe/output_file.hpp - a file that appears complete or not at all.
//
//   tframe::OutputFile out("cloud.ply");
//   out.write(data, n);   // into a unique temporary next to cloud.ply
//   out.commit();         // renamed over cloud.ply in one step
//   // (an exception, or destruction without commit(), removes the temporary)
//
// The rules (docs/robustness.md):
//   - The temporary is created in the output's directory with O_CREAT | O_EXCL |
//     O_NOFOLLOW under a random name no other run uses, so it never follows a symbolic
//     link, never opens an existing file, and concurrent runs never share one. It is
//     created with mode 0666, so the umask and the directory's default ACL apply.
//   - commit() gives the file the mode, owner and group of the file it replaces (as
//     `sed -i`; set-user/group-ID bits are dropped when the owner cannot be kept), then
//     rename(2)s it over the path: readers see the old file or the complete new one. A
//     symbolic link at the path is replaced by the file; what it pointed to is left
//     alone (as rename(2) and `sed -i` do). The path is inspected again just before.
//   - A path that exists and is not a regular file or a symbolic link (a directory, a
//     FIFO, a device) is an error before anything is written.
//   - Errors (std::runtime_error) name the output path and the system's reason.
//   - remove_temporaries() unlinks every live temporary and is async-signal-safe: a
//     program's SIGINT/SIGTERM handler calls it (the tframe tool does). At most 64
//     outputs are open at once in a program (more is an error, not a leak).
#pragma once

#include <cstddef>
#include <string>

namespace tframe {

class OutputFile {
public:
    /// Creates the temporary for `path`. Throws std::runtime_error if it cannot.
    explicit OutputFile(std::string path);
    ~OutputFile();  ///< removes the temporary unless committed
    OutputFile(const OutputFile&) = delete;
    OutputFile& operator=(const OutputFile&) = delete;

    /// Appends n bytes (unbuffered: write large blocks).
    void write(const void* data, std::size_t n);
    /// Puts the file in place. With sync, the data and the directory entry are flushed
    /// to the device first (fsync) so that the file survives a power loss.
    void commit(bool sync = false);

    const std::string& path() const { return path_; }
    const std::string& temporary() const { return temp_; }

    /// Removes the temporaries of every OutputFile not yet committed or destroyed.
    /// Async-signal-safe.
    static void remove_temporaries() noexcept;

private:
    [[noreturn]] void fail(const char* what, int err);
    void discard() noexcept;

    std::string path_;
    std::string temp_;
    int fd_ = -1;
    int slot_ = -1;
};

}  // namespace tframe
