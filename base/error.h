// flurry's one error type and one result type, for every library and command. An Error says
// what kind of failure it is (which picks the exit code, in one place: cli/exit_code.h), what is
// wrong and what would be right, and, where it stems from a scene key, that key's file:line:col.
// Programmer errors are asserts, not Errors; the step loop never throws.
#pragma once

#include <optional>
#include <string>
#include <utility>
#include <variant>

namespace flurry {

// A place in a text file the user wrote; line and column count from 1, 0 where unknown.
struct SourceLocation {
  std::string file;
  int line = 0, column = 0;
  std::string text() const {
    std::string out = file;
    if (line > 0) out.append(1, ':').append(std::to_string(line));
    if (line > 0 && column > 0) out.append(1, ':').append(std::to_string(column));
    return out;
  }
};

enum class ErrorKind {
  BadInput,     // a scene, option, checkpoint or path the user gave is wrong
  Io,           // reading or writing a file failed midway: a full disk, a file size limit, EIO
  Unreadable,   // an input file cannot be read or decoded (compare's inputs)
  NoGl,         // this machine cannot do it: no GL context, or a limit of the GL driver
  BlowUp,       // the simulation's state became non-finite
  Interrupted,  // Ctrl-C
};

struct Error {
  ErrorKind kind = ErrorKind::BadInput;
  std::string message;  // what is wrong and what would be right
  std::optional<SourceLocation> where;

  // "file:line:col: message", or the message alone.
  std::string text() const { return where ? where->text() + ": " + message : message; }
};

inline Error badInput(std::string message, std::optional<SourceLocation> where = std::nullopt) {
  return {ErrorKind::BadInput, std::move(message), std::move(where)};
}

inline Error ioError(std::string message) {
  return {ErrorKind::Io, std::move(message), std::nullopt};
}

// A value or the Error that kept it from being made.
template <typename T>
class [[nodiscard]] Result {
 public:
  Result(T value) : v_(std::move(value)) {}
  Result(Error error) : v_(std::move(error)) {}
  explicit operator bool() const { return std::holds_alternative<T>(v_); }
  T& operator*() { return std::get<T>(v_); }
  const T& operator*() const { return std::get<T>(v_); }
  T* operator->() { return &std::get<T>(v_); }
  const T* operator->() const { return &std::get<T>(v_); }
  const Error& error() const { return std::get<Error>(v_); }

 private:
  std::variant<T, Error> v_;
};

// Success, or the Error.
template <>
class [[nodiscard]] Result<void> {
 public:
  Result() = default;
  Result(Error error) : error_(std::move(error)) {}
  explicit operator bool() const { return !error_; }
  const Error& error() const { return *error_; }

 private:
  std::optional<Error> error_;
};
using Status = Result<void>;

}  // namespace flurry
