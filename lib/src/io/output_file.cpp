#include "brickvox/output_file.h"

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <random>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

namespace bvx {

namespace {
Status ioError(const std::string& target, const std::string& what) {
    return Status(ErrorCode::IoError, target + ": " + what + ": " + std::strerror(errno));
}
}  // namespace

Result<OutputFile> OutputFile::create(const std::string& target) {
    namespace fs = std::filesystem;
    if (target.empty()) return Status(ErrorCode::InvalidArgument, "an output needs a file name, got ''");
    const fs::path t(target);
    const fs::path dir = t.parent_path().empty() ? fs::path(".") : t.parent_path();
    std::random_device rd;
    for (int attempt = 0; attempt < 16; ++attempt) {
        char suffix[32];
        std::snprintf(suffix, sizeof suffix, ".%08x%08x.tmp", unsigned(rd()), unsigned(rd()));
        const std::string temp = (dir / ("." + t.filename().string() + suffix)).string();
        const int fd = ::open(temp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0644);
        if (fd >= 0) return OutputFile(target, temp, fd);
        if (errno != EEXIST) return ioError(target, "cannot create a temporary in " + dir.string());
    }
    return Status(ErrorCode::IoError, target + ": cannot create a temporary in " + dir.string() + ": every name taken");
}

OutputFile::OutputFile(OutputFile&& o) noexcept : mTarget(std::move(o.mTarget)), mTemp(std::move(o.mTemp)), mFd(o.mFd), mError(o.mError) {
    o.mFd = -1;
    o.mTemp.clear();
}

OutputFile::~OutputFile() { discard(); }

void OutputFile::discard() {
    if (mFd >= 0) ::close(mFd);
    mFd = -1;
    if (!mTemp.empty()) ::unlink(mTemp.c_str());
    mTemp.clear();
}

Status OutputFile::write(const void* data, std::size_t size) {
    if (!mError) return mError;
    if (mFd < 0) return Status(ErrorCode::IoError, mTarget + ": already committed");
    const char* p = static_cast<const char*>(data);
    while (size > 0) {
        const ssize_t n = ::write(mFd, p, size);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) {
            if (n == 0) errno = EIO;
            mError = ioError(mTarget, "write failed");
            return mError;
        }
        p += n;
        size -= std::size_t(n);
    }
    return Status::ok();
}

Status OutputFile::commit() {
    if (mFd < 0) return Status(ErrorCode::IoError, mTarget + ": already committed");
    Status s = mError;
    if (s && ::fsync(mFd) != 0) s = ioError(mTarget, "fsync failed");
    const int fd = mFd;
    mFd = -1;
    if (::close(fd) != 0 && s) s = ioError(mTarget, "close failed");
    if (s && ::rename(mTemp.c_str(), mTarget.c_str()) != 0) s = ioError(mTarget, "cannot rename " + mTemp + " over it");
    if (!s) {
        discard();
        return s;
    }
    mTemp.clear();
    // The rename itself reaches the disk with the directory's sync (best effort: not every file system has one).
    const std::string dir = std::filesystem::path(mTarget).parent_path().empty() ? "." : std::filesystem::path(mTarget).parent_path().string();
    if (const int d = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC); d >= 0) {
        ::fsync(d);
        ::close(d);
    }
    return Status::ok();
}

Status writeFileAtomically(const std::string& path, std::span<const std::uint8_t> bytes) {
    auto f = OutputFile::create(path);
    if (!f) return f.status();
    if (Status s = f->write(bytes.data(), bytes.size()); !s) return s;
    return f->commit();
}

}  // namespace bvx
