// `flurry --version`: what a bug report needs to say which flurry drew the frames.
#pragma once

#include <string>

namespace flurry::cli {

// Several lines: flurry's version and git commit, the GL renderer a context gets (or why none),
// FFmpeg's and libavcodec's versions and the x264 build libavcodec encodes with.
std::string versionText();

}  // namespace flurry::cli
