// Opening an input file the way every loader reports it: a missing file, a directory, a FIFO or a
// device is an IoError naming the path, before anything is read.
#pragma once
#include <filesystem>
#include <fstream>
#include <string>

#include "brickvox/status.h"

namespace bvx::detail {

inline Status openRegularFile(const std::string& path, std::ifstream& in) {
    namespace fs = std::filesystem;
    std::error_code ec;
    if (!fs::exists(path, ec)) return Status(ErrorCode::IoError, path + ": file not found");
    if (!fs::is_regular_file(path, ec)) return Status(ErrorCode::IoError, path + ": not a regular file");
    in.open(path, std::ios::binary);
    if (!in) return Status(ErrorCode::IoError, path + ": cannot open for reading");
    return Status::ok();
}

}  // namespace bvx::detail
