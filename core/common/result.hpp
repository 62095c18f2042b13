#pragma once
// Errors as values at I/O and user-input boundaries (DESIGN.md conventions).
// A failed operation returns an Error whose message names the file, the place (step, field) and
// what was expected; callers print it as is.

#include <cassert>
#include <string>
#include <utility>
#include <variant>

namespace haptoscope {

struct Error {
  std::string message;
};

// Builds "FILE: WHERE: WHAT" while leaving out empty parts.
[[nodiscard]] Error make_error(const std::string& file, const std::string& where, const std::string& what);

struct Unit {};

template <class T>
class [[nodiscard]] Result {
 public:
  Result(T value) : state_(std::move(value)) {}  // NOLINT(google-explicit-constructor)
  Result(Error error) : state_(std::move(error)) {}  // NOLINT(google-explicit-constructor)

  [[nodiscard]] bool ok() const { return std::holds_alternative<T>(state_); }
  explicit operator bool() const { return ok(); }

  [[nodiscard]] T& value() & {
    assert(ok());
    return std::get<T>(state_);
  }
  [[nodiscard]] const T& value() const& {
    assert(ok());
    return std::get<T>(state_);
  }
  [[nodiscard]] T&& value() && {
    assert(ok());
    return std::get<T>(std::move(state_));
  }
  [[nodiscard]] const Error& error() const {
    assert(!ok());
    return std::get<Error>(state_);
  }
  T* operator->() { return &value(); }
  const T* operator->() const { return &value(); }
  T& operator*() & { return value(); }
  const T& operator*() const& { return value(); }

 private:
  std::variant<T, Error> state_;
};

using Status = Result<Unit>;
inline Status ok_status() { return Unit{}; }

}  // namespace haptoscope
