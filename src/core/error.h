#pragma once
// Content and I/O errors are values: they name the file, where in it, and what is wrong.
#include <optional>
#include <string>
#include <utility>
#include <variant>

namespace hybrid {

struct Error {
  std::string file;   // the input the error is about ("" for none)
  std::string where;  // a JSON pointer, line number, argument name... ("" for none)
  std::string what;

  // "file: where: what", the form every command prints after "error: ".
  std::string message() const {
    std::string m;
    if (!file.empty()) m += file + ": ";
    if (!where.empty()) m += where + ": ";
    return m + what;
  }
};

// A value or the Error that kept it from being made.
template <class T>
class Expected {
 public:
  Expected(T value) : v_(std::move(value)) {}
  Expected(Error error) : v_(std::move(error)) {}
  bool ok() const { return v_.index() == 0; }
  explicit operator bool() const { return ok(); }
  T& value() { return std::get<0>(v_); }
  const T& value() const { return std::get<0>(v_); }
  T& operator*() { return value(); }
  T* operator->() { return &value(); }
  const Error& error() const { return std::get<1>(v_); }

 private:
  std::variant<T, Error> v_;
};

// For operations with nothing to return.
using Status = std::optional<Error>;

}  // namespace hybrid
