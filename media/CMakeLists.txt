# Images and video on the CPU: PNG reading and writing (libpng), image comparison, and the video
# encoder, muxer and GIF writer (FFmpeg's libraries). No GL: the regression suites and the tests
# that only read, compare or encode frames link this and not the renderer.
pkg_check_modules(PNG REQUIRED IMPORTED_TARGET libpng)

add_library(flurry_media STATIC image.cpp compare.cpp video.cpp video_muxer.cpp video_gif.cpp
                             yuv_dither.cpp)
# video_muxer.h is the encoder's own: FFmpeg's types stay inside this library.
flurry_include_root(flurry_media media HEADERS image.h compare.h video.h yuv_dither.h)
target_link_libraries(flurry_media PUBLIC flurry_base
                      PRIVATE flurry_io PkgConfig::PNG PkgConfig::FFMPEG flurry_warnings)
