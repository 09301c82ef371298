#pragma once
// Expected<T>: a value or an Error, for everything that can fail at start-up
// (config validation, file loading, stage creation). The run phase never builds one:
// its steps return status enums instead, because an Error owns a std::string.
#include <cassert>
#include <string>
#include <utility>
#include <variant>

namespace adit {

// A human-readable error that names what is wrong: the file, line, field and value.
struct Error {
  std::string message;
};

inline Error make_error(std::string message) { return Error{std::move(message)}; }

template <class T>
class [[nodiscard]] Expected {
 public:
  Expected(T value) : storage_(std::move(value)) {}       // NOLINT: implicit by design
  Expected(Error error) : storage_(std::move(error)) {}   // NOLINT: implicit by design

  bool has_value() const noexcept { return storage_.index() == 0; }
  explicit operator bool() const noexcept { return has_value(); }

  T& value() & { assert(has_value()); return std::get<0>(storage_); }
  const T& value() const& { assert(has_value()); return std::get<0>(storage_); }
  T&& value() && { assert(has_value()); return std::get<0>(std::move(storage_)); }
  T& operator*() & { return value(); }
  const T& operator*() const& { return value(); }
  T* operator->() { return &value(); }
  const T* operator->() const { return &value(); }

  const Error& error() const { assert(!has_value()); return std::get<1>(storage_); }

 private:
  std::variant<T, Error> storage_;
};

// Expected<void>: success or an Error.
template <>
class [[nodiscard]] Expected<void> {
 public:
  Expected() = default;
  Expected(Error error) : error_(std::move(error)), ok_(false) {}  // NOLINT: implicit by design

  bool has_value() const noexcept { return ok_; }
  explicit operator bool() const noexcept { return ok_; }
  const Error& error() const { assert(!ok_); return error_; }

 private:
  Error error_{};
  bool ok_ = true;
};

using Status = Expected<void>;

}  // namespace adit
