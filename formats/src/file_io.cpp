#include "verve/formats/file_io.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <random>
#include <string>

namespace verve::fmt {

namespace {

FormatError io_error(const std::filesystem::path& path, const std::string& what) {
    return make_error(ErrorCode::IoError, 0, what + " '" + path.string() + "': " + std::strerror(errno));
}

// Closes a descriptor on every path out of a function.
struct Fd {
    int fd = -1;
    ~Fd() {
        if (fd >= 0) ::close(fd);
    }
};

}  // namespace

Result<std::vector<std::uint8_t>> read_file(const std::filesystem::path& path, std::uint64_t max_bytes) {
    Fd file{::open(path.c_str(), O_RDONLY | O_CLOEXEC)};
    if (file.fd < 0) return io_error(path, "cannot open");
    const auto too_large = [&](std::uint64_t at) {
        return make_error(
            ErrorCode::IoError, at,
            "'" + path.string() + "' is larger than the limit of " + std::to_string(max_bytes) + " bytes");
    };
    // Read until end of file instead of trusting st_size (pipes and /proc files report 0, devices
    // lie). A regular file's size only sizes the buffer (one byte more, to see the end), so it is
    // read with one allocation and no copy; anything else grows it geometrically.
    const std::uint64_t limit = max_bytes == UINT64_MAX ? max_bytes : max_bytes + 1;  // one byte past the limit
    std::uint64_t first = std::uint64_t{1} << 20;
    struct stat info {};
    if (::fstat(file.fd, &info) == 0 && S_ISREG(info.st_mode) && info.st_size > 0) {
        const auto size = static_cast<std::uint64_t>(info.st_size);
        if (size > max_bytes) return too_large(max_bytes);  // refused before a byte is held
        first = size + 1;
    }
    std::vector<std::uint8_t> bytes(static_cast<std::size_t>(std::min(first, limit)));
    std::size_t at = 0;
    for (;;) {
        if (at == bytes.size()) {
            if (at >= limit) return too_large(at);
            bytes.resize(
                static_cast<std::size_t>(std::min<std::uint64_t>(at + std::max<std::size_t>(at, 1 << 20), limit)));
        }
        const ssize_t n = ::read(file.fd, bytes.data() + at, bytes.size() - at);
        if (n < 0) {
            if (errno == EINTR) continue;
            return io_error(path, "cannot read");
        }
        if (n == 0) break;
        at += static_cast<std::size_t>(n);
    }
    if (at > max_bytes) return too_large(max_bytes);
    bytes.resize(at);
    if (bytes.capacity() - at > (1 << 20)) bytes.shrink_to_fit();
    return bytes;
}

namespace {

Result<void> write_all(int fd, const std::filesystem::path& name, std::span<const std::uint8_t> bytes, Flush flush) {
    std::size_t written = 0;
    while (written < bytes.size()) {
        const ssize_t n = ::write(fd, bytes.data() + written, bytes.size() - written);
        if (n < 0) {
            if (errno == EINTR) continue;
            return io_error(name, "cannot write");
        }
        written += static_cast<std::size_t>(n);
    }
    if (flush == Flush::ToDisk && ::fsync(fd) != 0) return io_error(name, "cannot flush");
    return {};
}

}  // namespace

Result<void> write_file_atomic(const std::filesystem::path& path, std::span<const std::uint8_t> bytes, Flush flush) {
    const std::filesystem::path dir = path.has_parent_path() ? path.parent_path() : std::filesystem::path(".");
    // A unique name beside the target, so the final rename stays within one file system.
    std::random_device rd;
    const std::string suffix = ".tmp." + std::to_string(::getpid()) + "." + std::to_string(rd());
    const std::filesystem::path tmp = dir / (path.filename().string() + suffix);

    // First choice: an unnamed O_TMPFILE, given the temporary name only once it is complete, just
    // before the rename. A process killed while writing (SIGKILL, out of memory) then leaves no
    // stray temporary behind: the kernel frees an unnamed file with its last descriptor.
    int fd = ::open(dir.c_str(), O_TMPFILE | O_WRONLY | O_CLOEXEC, 0644);
    if (fd >= 0) {
        Fd unnamed{fd};
        if (auto w = write_all(fd, tmp, bytes, flush); !w) return w;
        const std::string self = "/proc/self/fd/" + std::to_string(fd);
        if (::linkat(AT_FDCWD, self.c_str(), AT_FDCWD, tmp.c_str(), AT_SYMLINK_FOLLOW) == 0) {
            if (::rename(tmp.c_str(), path.c_str()) != 0) {
                FormatError e = io_error(path, "cannot rename into place");
                ::unlink(tmp.c_str());
                return e;
            }
            return {};
        }
        // No /proc to link through: fall back to a named temporary below.
    }

    fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
    // Named after the file asked for: the temporary's name is ours, not the user's (a missing
    // folder then reads "cannot write 'dir/out.vmesh': No such file or directory").
    if (fd < 0) return io_error(path, "cannot write");
    auto fail = [&](FormatError e) -> Result<void> {
        if (fd >= 0) ::close(fd);
        ::unlink(tmp.c_str());
        return e;
    };
    if (auto w = write_all(fd, tmp, bytes, flush); !w) return fail(w.error());
    if (::close(fd) != 0) {
        fd = -1;
        return fail(io_error(tmp, "cannot close"));
    }
    fd = -1;
    if (::rename(tmp.c_str(), path.c_str()) != 0) return fail(io_error(tmp, "cannot rename into place"));
    return {};
}

}  // namespace verve::fmt
