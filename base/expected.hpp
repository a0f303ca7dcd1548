// Expected<T>: a value or an Error, for failures at the boundaries (files, devices, GL). std::expected is C++23 and
// GCC 12 only offers it under -std=c++23, so riftlab carries this small own type.
#pragma once

#include <cassert>
#include <string>
#include <utility>
#include <variant>

namespace riftlab {

enum class ErrorCode {
    kInvalidArgument,   // a parameter or option has a bad value
    kParse,             // malformed input (file, report, config)
    kNotFound,          // file or device missing
    kPermissionDenied,  // device or file not accessible
    kBusy,              // device held by another process
    kIo,                // read/write failure, unplugged device
    kUnsupported,       // feature not available here (no display, no GL)
    kInternal,
};

struct Error {
    ErrorCode code = ErrorCode::kInternal;
    std::string message;  // complete sentence(s) for a person: what failed and, where possible, what to do
};

template <typename T>
class [[nodiscard]] Expected {
public:
    Expected(T value) : v_(std::move(value)) {}      // NOLINT: implicit by design, like std::expected
    Expected(Error error) : v_(std::move(error)) {}  // NOLINT

    bool ok() const { return v_.index() == 0; }
    explicit operator bool() const { return ok(); }

    T& value() & {
        assert(ok());
        return std::get<0>(v_);
    }
    const T& value() const& {
        assert(ok());
        return std::get<0>(v_);
    }
    T&& value() && {
        assert(ok());
        return std::get<0>(std::move(v_));
    }
    T& operator*() & { return value(); }
    const T& operator*() const& { return value(); }
    T* operator->() { return &value(); }
    const T* operator->() const { return &value(); }

    const Error& error() const {
        assert(!ok());
        return std::get<1>(v_);
    }

private:
    std::variant<T, Error> v_;
};

// Expected<void>: success or an Error.
template <>
class [[nodiscard]] Expected<void> {
public:
    Expected() = default;
    Expected(Error error) : error_(std::move(error)), ok_(false) {}  // NOLINT
    bool ok() const { return ok_; }
    explicit operator bool() const { return ok_; }
    const Error& error() const {
        assert(!ok_);
        return error_;
    }

private:
    Error error_;
    bool ok_ = true;
};

inline Error makeError(ErrorCode code, std::string message) { return Error{code, std::move(message)}; }

}  // namespace riftlab
