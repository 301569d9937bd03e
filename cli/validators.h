// Option checks that reject NaN and infinity and say what is wanted in words ("--fps: 0 is not
// a positive number"), where CLI11's own print their bounds to 309 digits and let NaN through.
#pragma once

#include <CLI/CLI.hpp>
#include <cstdint>
#include <optional>
#include <string>

#include "base/error.h"

namespace flurry::cli {

// A finite number > 0.
const CLI::Validator& positiveNumber();
// A finite number >= 0.
const CLI::Validator& nonNegativeNumber();
// A finite number in [lo, hi].
CLI::Validator numberIn(double lo, double hi);
// A size in bytes: "512M", "4G" (powers of 1024), or a plain number of bytes.
const CLI::Validator& byteSize();
// A file name ending in `extension` (".csv"): what the option writes is that format.
CLI::Validator fileNameEnding(std::string extension, std::string format);

// An output path that may be written: absent, or a regular file (io::checkOutputTarget). A
// device, FIFO, folder or symbolic link there is refused before any work is done.
const CLI::Validator& replaceableOutput();

// --frames DIR: a folder, refused when it names a video or PNG file (out/fw.mp4 made a folder
// named fw.mp4 and no video), with the -o that was meant.
const CLI::Validator& framesFolder();

}  // namespace flurry::cli
