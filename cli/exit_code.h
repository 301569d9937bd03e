// The one place where an error's kind becomes the process's exit code, and the one way the
// commands report an Error.
#pragma once

#include <iostream>
#include <string_view>

#include "base/error.h"

namespace flurry::cli {

// A switch without default: a new ErrorKind without an exit code does not compile (-Wswitch,
// -Werror=return-type).
constexpr int exitCode(ErrorKind kind) {
  switch (kind) {
    case ErrorKind::BadInput:
      return 2;
    case ErrorKind::Io:
      return 74;  // EX_IOERR of sysexits.h: the input was fine, the file system failed
    case ErrorKind::Unreadable:
      return 4;  // `flurry compare`'s inputs (OpenImageIO idiff's convention)
    case ErrorKind::NoGl:
      return 1;  // the machine cannot do it
    case ErrorKind::BlowUp:
      return 3;
    case ErrorKind::Interrupted:
      return 130;  // 128 + SIGINT, as shells report it
  }
  return 2;  // not reached: every kind is a case above
}

// Every kind, for the test that holds docs/commands.md's table to exitCode().
inline constexpr ErrorKind kErrorKinds[] = {ErrorKind::BadInput,   ErrorKind::Io,
                                            ErrorKind::Unreadable, ErrorKind::NoGl,
                                            ErrorKind::BlowUp,     ErrorKind::Interrupted};

inline constexpr int kOk = 0;
inline constexpr int kNoGl = exitCode(ErrorKind::NoGl);
inline constexpr int kBadInput = exitCode(ErrorKind::BadInput);
inline constexpr int kIoError = exitCode(ErrorKind::Io);
inline constexpr int kBlowUp = exitCode(ErrorKind::BlowUp);
inline constexpr int kInterruptedExit = exitCode(ErrorKind::Interrupted);

// Prints the error (prefixed by the command, "flurry render: ...", when it has no file
// location) to stderr and returns its exit code.
inline int report(const Error& error, std::string_view command) {
  if (error.where || command.empty())
    std::cerr << error.text() << "\n";
  else
    std::cerr << command << ": " << error.message << "\n";
  return exitCode(error.kind);
}

}  // namespace flurry::cli
