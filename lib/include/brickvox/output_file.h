// Writing a file whole or not at all: every file brickvox, its tools and samples write goes through
// this, so a full disk, a crash or a link in the way never leaves a half-written or misdirected file.
#pragma once
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>

#include "brickvox/status.h"

namespace bvx {

// A file being written: a fresh temporary in the target's directory (a random name, created with
// O_CREAT | O_EXCL | O_NOFOLLOW, so nothing there is reused or followed), renamed over the target by
// commit() once every write succeeded and the data reached the disk (fsync). Until then the target
// is left as it was; a writer destroyed without commit() removes its temporary. A symbolic link at
// the target is replaced, not written through. Errors name the target and the reason (strerror).
// Thread safety: one thread at a time per OutputFile.
class OutputFile {
public:
    // Fails (IoError) when the temporary cannot be made, e.g. the directory does not exist.
    static Result<OutputFile> create(const std::string& target);
    OutputFile(OutputFile&& o) noexcept;
    OutputFile& operator=(OutputFile&&) = delete;
    OutputFile(const OutputFile&) = delete;
    ~OutputFile();

    // Appends `size` bytes (every short write retried, every error kept: the first is reported by
    // write and again by commit).
    Status write(const void* data, std::size_t size);
    // The temporary's path, for a library that writes the file by name itself (OpenVDB); commit()
    // then syncs what it wrote.
    const std::string& temporaryPath() const { return mTemp; }
    // fsync, close, rename over the target (and fsync the directory). On failure the temporary is
    // removed and the target left as it was.
    Status commit();

private:
    OutputFile(std::string target, std::string temp, int fd) : mTarget(std::move(target)), mTemp(std::move(temp)), mFd(fd) {}
    void discard();
    std::string mTarget, mTemp;
    int mFd = -1;
    Status mError;
};

// The whole of `bytes` as `path`, through an OutputFile.
Status writeFileAtomically(const std::string& path, std::span<const std::uint8_t> bytes);

}  // namespace bvx
