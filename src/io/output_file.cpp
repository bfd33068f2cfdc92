// src/io/output_file.cpp - a file that appears complete or not at all
// (include/tframe/output_file.hpp).
#include "tframe/output_file.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <mutex>
#include <random>
#include <string>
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

/// A suffix no other run picks: 16 random hex digits.
std::string random_suffix() {
    static std::atomic<std::uint64_t> counter{0};
    thread_local std::mt19937_64 rng = [] {
        std::random_device rd;
        return std::mt19937_64((std::uint64_t(rd()) << 32) ^ rd() ^ std::uint64_t(::getpid()));
    }();
    const std::uint64_t x = rng() ^ (counter.fetch_add(1) * 0x9E3779B97F4A7C15ull);
    char buf[17];
    std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(x));
    return buf;
}

/// What replace() must keep of the file it replaces, read just before it does.
struct Existing {
    bool regular = false;
    struct stat st {};
};

}  // namespace

/// The file at the output path now: nothing, a regular file (kept: its mode and owner)
/// or a symbolic link (replaced); anything else is an error.
static Existing inspect(const std::string& path) {
    Existing e;
    if (::lstat(path.c_str(), &e.st) == 0) {
        if (S_ISDIR(e.st.st_mode)) throw std::runtime_error(path + ": is a directory");
        if (!S_ISREG(e.st.st_mode) && !S_ISLNK(e.st.st_mode))
            throw std::runtime_error(path +
                                     ": exists and is not a regular file (a FIFO, socket or device); tframe "
                                     "replaces only regular files");
        e.regular = S_ISREG(e.st.st_mode);
    } else if (errno != ENOENT) {
        throw std::runtime_error(path + ": cannot inspect the output: " + std::strerror(errno));
    }
    return e;
}

OutputFile::OutputFile(std::string path) : path_(std::move(path)) {
    if (path_.empty()) throw std::runtime_error("output path is empty");
    if (path_.back() == '/') throw std::runtime_error(path_ + ": is a directory name, not a file name");
    (void)inspect(path_);
    // A hidden name in the same directory (so rename is atomic), unique per run; the
    // output's name is cut to 200 bytes in it, so a name near the 255-byte limit works.
    // Created with O_EXCL (never an existing file, never through a link) and mode 0666,
    // so the umask and the directory's default ACL apply as to any new file. The name
    // is registered for removal before the file exists, with signals blocked.
    const std::string stem = directory_of(path_) + "/." + base_of(path_).substr(0, 200) + ".tframe-";
    for (int attempt = 0; attempt < 100 && fd_ < 0; ++attempt) {
        std::string name = stem + random_suffix();
        BlockSignals block;
        slot_ = claim_slot(name);
        if (slot_ < 0)
            throw std::runtime_error(path_ + ": cannot create a temporary: " + std::to_string(kSlots) +
                                     " outputs are already open in this program");
        fd_ = ::open(name.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0666);
        if (fd_ >= 0) {
            temp_ = std::move(name);
            break;
        }
        const int err = errno;
        release_slot(slot_);
        slot_ = -1;
        if (err != EEXIST) fail("cannot create a temporary file in its directory", err);
    }
    if (fd_ < 0) fail("cannot create a temporary file in its directory", EEXIST);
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
        if (w == 0) fail("cannot write", EIO);  // (no progress: never loop on it)
        p += w;
        n -= std::size_t(w);
    }
}

void OutputFile::commit(bool sync) {
    if (fd_ < 0) throw std::runtime_error(path_ + ": commit after commit or failure");
    // The file replaced, as it is now: its mode, owner and group carry over (as sed -i
    // keeps them); when the owner cannot be kept, set-user/group-ID bits are dropped.
    Existing old;
    try {
        old = inspect(path_);
    } catch (const std::exception& e) {
        const std::string message = e.what();
        discard();
        throw std::runtime_error(message + " (it changed while the output was written)");
    }
    if (old.regular) {
        mode_t mode = old.st.st_mode & 07777;
        if (::fchown(fd_, old.st.st_uid, old.st.st_gid) != 0) mode &= ~mode_t(S_ISUID | S_ISGID);
        if (::fchmod(fd_, mode) != 0) fail("cannot set the file's mode", errno);
    }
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
