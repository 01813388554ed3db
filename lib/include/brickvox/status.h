// Errors as values: no exception crosses the public API.
#pragma once
#include <cstdint>
#include <string>
#include <utility>
#include <variant>

namespace bvx {

enum class ErrorCode {
    Ok = 0,
    InvalidArgument,  // bad parameter: resolution, grid, stride, index
    IoError,          // file missing or unreadable
    ParseError,       // file readable but malformed
    Unsupported,      // valid input that this build does not handle
    OutOfMemory,      // a buffer would exceed a limit
    DeviceError,      // backend failure
};

const char* toString(ErrorCode code);

// Thread safety (Status and Result): values, like std::string: concurrent reads of one object
// are safe; a write needs exclusive access.
class [[nodiscard]] Status {
public:
    Status() = default;
    Status(ErrorCode code, std::string message, std::int32_t vkResult = 0)
        : mCode(code), mMessage(std::move(message)), mVkResult(vkResult) {}
    static Status ok() { return {}; }
    bool isOk() const { return mCode == ErrorCode::Ok; }
    explicit operator bool() const { return isOk(); }
    ErrorCode code() const { return mCode; }
    const std::string& message() const { return mMessage; }
    // The VkResult of the failed Vulkan call behind this error (e.g. -2 for
    // VK_ERROR_OUT_OF_DEVICE_MEMORY, -4 for VK_ERROR_DEVICE_LOST); 0 when no Vulkan call failed.
    std::int32_t vkResult() const { return mVkResult; }
    // The same error with `context` in front of its message (code and VkResult kept).
    Status prefixed(const std::string& context) const { return Status(mCode, context + mMessage, mVkResult); }

private:
    ErrorCode mCode = ErrorCode::Ok;
    std::string mMessage;
    std::int32_t mVkResult = 0;
};

// A value or the Status that explains why there is none.
template <typename T>
class [[nodiscard]] Result {
public:
    Result(T value) : mData(std::move(value)) {}
    Result(Status error) : mData(std::move(error)) {}
    bool isOk() const { return mData.index() == 0; }
    explicit operator bool() const { return isOk(); }
    T& value() & { return std::get<0>(mData); }
    const T& value() const& { return std::get<0>(mData); }
    T&& value() && { return std::get<0>(std::move(mData)); }
    T* operator->() { return &value(); }
    const T* operator->() const { return &value(); }
    T& operator*() & { return value(); }
    const T& operator*() const& { return value(); }
    Status status() const { return isOk() ? Status::ok() : std::get<1>(mData); }

private:
    std::variant<T, Status> mData;
};

}  // namespace bvx
