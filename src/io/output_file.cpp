// src/io/output_file.cpp - a file that appears complete or not at all
// (include/tframe/output_file.hpp).
#include "tframe/output_file.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <mutex>
#include <stdexcept>

namespace tframe {

namespace {

/// The temporaries alive now, for remove_temporaries() (called from signal handlers:
/// fixed storage, atomics, no locks on the reading side).
constexpr int kSlots = 64;
constexpr std::size_t kMaxPath = 4096;
struct Slot {
    std::atomic<bool> live{false};
    char path[kMaxPath];
};
Slot g_slots[kSlots];
std::mutex g_slots_mutex;  // writers only

int claim_slot(const std::string& path) {
    if (path.size() >= kMaxPath) return -1;
    std::lock_guard<std::mutex> lock(g_slots_mutex);
    for (int i = 0; i < kSlots; ++i)
        if (!g_slots[i].live.load()) {
            std::memcpy(g_slots[i].path, path.c_str(), path.size() + 1);
            g_slots[i].live.store(true);
            return i;
        }
    return -1;
}

void release_slot(int slot) {
    if (slot >= 0) g_slots[slot].live.store(false);
}

/// Signals blocked for the lifetime of the object (so that a temporary is never created
/// without being registered for removal).
class BlockSignals {
public:
    BlockSignals() {
        sigset_t all;
        sigfillset(&all);
        pthread_sigmask(SIG_BLOCK, &all, &old_);
    }
    ~BlockSignals() { pthread_sigmask(SIG_SETMASK, &old_, nullptr); }
    BlockSignals(const BlockSignals&) = delete;
    BlockSignals& operator=(const BlockSignals&) = delete;

private:
    sigset_t old_;
};

std::string directory_of(const std::string& path) {
    const auto slash = path.rfind('/');
    if (slash == std::string::npos) return ".";
    if (slash == 0) return "/";
    return path.substr(0, slash);
}

std::string base_of(const std::string& path) {
    const auto slash = path.rfind('/');
    return slash == std::string::npos ? path : path.substr(slash + 1);
}

unsigned default_mode() {
    // The umask can only be read by setting it; put it straight back.
    const mode_t mask = ::umask(0);
    ::umask(mask);
    return 0666u & ~unsigned(mask);
}

}  // namespace

OutputFile::OutputFile(std::string path) : path_(std::move(path)) {
    if (path_.empty()) throw std::runtime_error("output path is empty");
    if (path_.back() == '/') throw std::runtime_error(path_ + ": is a directory name, not a file name");
    struct stat st;
    if (::lstat(path_.c_str(), &st) == 0) {
        if (S_ISDIR(st.st_mode)) throw std::runtime_error(path_ + ": is a directory");
        if (S_ISREG(st.st_mode)) {
            mode_ = unsigned(st.st_mode & 07777);
            replace_mode_known_ = true;
        } else if (!S_ISLNK(st.st_mode)) {
            throw std::runtime_error(path_ +
                                     ": exists and is not a regular file (a FIFO, socket or device); tframe "
                                     "replaces only regular files");
        }
    } else if (errno != ENOENT) {
        fail("cannot inspect the output", errno);
    }
    if (!replace_mode_known_) mode_ = default_mode();
    // A hidden name in the same directory (so rename is atomic), unique per run; the
    // output's name is cut to 200 bytes in it, so a name near the 255-byte limit works.
    std::string name = directory_of(path_) + "/." + base_of(path_).substr(0, 200) + ".tframe-XXXXXX";
    BlockSignals block;
    fd_ = ::mkostemp(name.data(), O_CLOEXEC);
    if (fd_ < 0) fail("cannot create a temporary file in its directory", errno);
    temp_ = std::move(name);
    slot_ = claim_slot(temp_);
}

OutputFile::~OutputFile() { discard(); }

void OutputFile::discard() noexcept {
    if (fd_ >= 0) {
        ::close(fd_);
        fd_ = -1;
    }
    if (!temp_.empty()) {
        BlockSignals block;
        ::unlink(temp_.c_str());
        release_slot(slot_);
        slot_ = -1;
        temp_.clear();
    }
}

void OutputFile::fail(const char* what, int err) {
    const std::string message = path_ + ": " + what + ": " + std::strerror(err);
    discard();
    throw std::runtime_error(message);
}

void OutputFile::write(const void* data, std::size_t n) {
    if (fd_ < 0) throw std::runtime_error(path_ + ": write after commit or failure");
    const char* p = static_cast<const char*>(data);
    while (n > 0) {
        const ssize_t w = ::write(fd_, p, n);
        if (w < 0) {
            if (errno == EINTR) continue;
            fail("cannot write", errno);
        }
        p += w;
        n -= std::size_t(w);
    }
}

void OutputFile::commit(bool sync) {
    if (fd_ < 0) throw std::runtime_error(path_ + ": commit after commit or failure");
    if (::fchmod(fd_, mode_t(mode_)) != 0) fail("cannot set the file's mode", errno);
    if (sync && ::fsync(fd_) != 0) fail("cannot flush the file to its device", errno);
    if (::close(fd_) != 0) {
        fd_ = -1;
        fail("cannot write", errno);
    }
    fd_ = -1;
    {
        BlockSignals block;
        if (::rename(temp_.c_str(), path_.c_str()) != 0) {
            const int err = errno;
            fail("cannot put the file in place", err);
        }
        release_slot(slot_);
        slot_ = -1;
        temp_.clear();
    }
    if (sync) {
        const int dir = ::open(directory_of(path_).c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
        if (dir >= 0) {
            ::fsync(dir);
            ::close(dir);
        }
    }
}

void OutputFile::remove_temporaries() noexcept {
    for (auto& s : g_slots)
        if (s.live.load()) ::unlink(s.path);
}

}  // namespace tframe
