// Expected failures as values (docs/engine.md, "Two kinds of failure"): a missing file, a shader
// that does not compile, an unsupported format. The message says what, where (file:line, path)
// and what to do; the caller decides whether to report it, retry or fall back. Vulkan calls that
// should never fail throw instead (see vk_check.h).
#pragma once

#include <string>
#include <utility>
#include <variant>

namespace wrinkle {

struct Error {
  std::string message;
  /// The input's fault found late, where the work that reads it runs (an image whose decoding was
  /// left for its texture's upload, and fails there): front ends exit as for bad input (2).
  bool badInput = false;
};

/// Either a value or an Error. A small stand-in for C++23 std::expected.
template <class T>
class [[nodiscard]] Result {
 public:
  Result(T value) : v_(std::move(value)) {}  // NOLINT(google-explicit-constructor)
  Result(Error error) : v_(std::move(error)) {}  // NOLINT(google-explicit-constructor)

  bool ok() const { return v_.index() == 0; }
  explicit operator bool() const { return ok(); }

  T& value() & { return std::get<0>(v_); }
  const T& value() const& { return std::get<0>(v_); }
  T&& value() && { return std::get<0>(std::move(v_)); }
  T* operator->() { return &value(); }
  const T* operator->() const { return &value(); }
  T& operator*() & { return value(); }
  const T& operator*() const& { return value(); }

  const Error& error() const { return std::get<1>(v_); }

 private:
  std::variant<T, Error> v_;
};

/// Success or an Error, for operations that produce nothing.
class [[nodiscard]] Status {
 public:
  Status() = default;
  Status(Error error) : error_(std::move(error)), ok_(false) {}  // NOLINT(google-explicit-constructor)

  bool ok() const { return ok_; }
  explicit operator bool() const { return ok_; }
  const Error& error() const { return error_; }

 private:
  Error error_;
  bool ok_ = true;
};

}  // namespace wrinkle
