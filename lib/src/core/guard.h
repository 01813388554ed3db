// No exception crosses the public API: guarded() runs a public entry point's body and turns a
// std::bad_alloc into OutOfMemory and any other std::exception into DeviceError, naming `what`.
#pragma once
#include <exception>
#include <new>
#include <string>

#include "brickvox/status.h"

namespace bvx::detail {

template <typename Fn>
auto guarded(const char* what, const char* onFailure, Fn&& fn) -> decltype(fn()) {
    try {
        return fn();
    } catch (const std::bad_alloc&) {
        return Status(ErrorCode::OutOfMemory, std::string(what) + ": out of host memory" + onFailure);
    } catch (const std::exception& e) {
        return Status(ErrorCode::DeviceError, std::string(what) + " failed: " + e.what() + onFailure);
    }
}

}  // namespace bvx::detail
