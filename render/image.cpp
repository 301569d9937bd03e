#include "render/image.h"

#include <png.h>

#include <algorithm>
#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstring>

#include "io/output_file.h"

#define STBI_ONLY_PNG
#define STBI_ONLY_JPEG
#define STBI_ONLY_BMP
#define STBI_ONLY_TGA
#define STB_IMAGE_IMPLEMENTATION
#define STBI_FAILURE_USERMSG
#include <stb/stb_image.h>

namespace flurry::render {
namespace {

// libpng reports errors by longjmp; this function holds no C++ objects with destructors
// between setjmp and the calls that may jump.
bool encodePng(const Image& image, std::FILE* file, const char** message) {
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  if (!png) return false;
  png_infop info = png_create_info_struct(png);
  if (!info || setjmp(png_jmpbuf(png))) {
    *message = "libpng failed";
    png_destroy_write_struct(&png, &info);
    return false;
  }
  png_init_io(png, file);
  png_set_compression_level(png, 1);
  png_set_filter(png, PNG_FILTER_TYPE_BASE, PNG_FILTER_SUB);
  png_set_IHDR(png, info, png_uint_32(image.width), png_uint_32(image.height), 8,
               PNG_COLOR_TYPE_RGB_ALPHA, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_BASE,
               PNG_FILTER_TYPE_BASE);
  png_write_info(png, info);
  for (int y = 0; y < image.height; ++y)
    png_write_row(png, const_cast<png_bytep>(image.pixel(0, y)));
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  return true;
}

// The most pixels an input may declare: the renderer's largest frame, 16384 x 16384.
constexpr std::uint64_t kMaxImagePixels = 16384ull * 16384;
// deflate's best ratio is 1032:1, so a PNG's data cannot hold more than that many bytes of
// pixels per byte of file (plus its headers).
constexpr std::uint64_t kDeflateRatio = 1032;

// The size a file declares: a PNG's from its IHDR chunk as written (stb refuses some sizes in its
// own words, "too large"), other formats' from stb. False when there is no header to read.
struct Declared {
  std::uint64_t width = 0, height = 0, channels = 0, fileBytes = 0;
  bool png = false;
};

bool readDeclared(const std::string& path, Declared& d) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) return false;
  unsigned char h[26] = {};
  const bool header = std::fread(h, 1, sizeof h, f) == sizeof h;
  d.png =
      header && std::memcmp(h, "\x89PNG\r\n\x1a\n", 8) == 0 && std::memcmp(h + 12, "IHDR", 4) == 0;
  std::fseek(f, 0, SEEK_END);
  d.fileBytes = std::uint64_t(std::max(0L, std::ftell(f)));
  std::fseek(f, 0, SEEK_SET);
  int w = 0, ht = 0, n = 0;
  const bool known = d.png || stbi_info_from_file(f, &w, &ht, &n) != 0;
  std::fclose(f);
  if (!known) return false;
  if (!d.png) {
    d.width = std::uint64_t(w), d.height = std::uint64_t(ht), d.channels = std::uint64_t(n);
    return true;
  }
  auto be = [&](int at) {
    return std::uint64_t(h[at]) << 24 | std::uint64_t(h[at + 1]) << 16 |
           std::uint64_t(h[at + 2]) << 8 | std::uint64_t(h[at + 3]);
  };
  static const std::uint64_t channelsOfType[7] = {1, 0, 3, 1, 2, 0, 4};  // by colour type
  d.width = be(16), d.height = be(20);
  d.channels = h[25] < 7 ? channelsOfType[h[25]] : 4;
  return true;
}

// Refuses, before stb allocates anything, an image that declares more pixels than flurry
// renders, or a PNG that declares more than its file could hold (a 1 MB PNG declaring
// 16000 x 16000 made compare take 3.1 GB and 57 s). Unreadable headers are left to stb.
bool plausibleSize(const std::string& path, std::string& error) {
  Declared d;
  if (!readDeclared(path, d)) return true;
  const std::uint64_t pixels = d.width * d.height;
  const std::string size = std::to_string(d.width) + "x" + std::to_string(d.height);
  if (pixels > kMaxImagePixels) {
    error = path + ": declares " + size + " pixels, more than flurry reads (16384x16384)";
    return false;
  }
  if (d.png && pixels * d.channels > kDeflateRatio * d.fileBytes + 65536) {
    error = path + ": declares " + size + " pixels, more than its " + std::to_string(d.fileBytes) +
            " bytes can hold; the file is damaged or truncated";
    return false;
  }
  return true;
}

}  // namespace

bool writePng(const Image& image, const std::string& path, std::string& error) {
  io::OutputFile file(path);
  if (!file.ok()) {
    error = file.error();
    return false;
  }
  const char* message = "";
  if (!encodePng(image, file.file(), &message)) {
    error = path + ": writing the PNG failed (" + message + ")";
    return false;  // the temporary goes with `file`
  }
  if (!file.commit()) {
    error = file.error();
    return false;
  }
  return true;
}

bool readImage(const std::string& path, Image& image, std::string& error) {
  if (!plausibleSize(path, error)) return false;
  int w = 0, h = 0, channels = 0;
  stbi_uc* data = stbi_load(path.c_str(), &w, &h, &channels, 4);
  if (!data) {
    std::FILE* probe = std::fopen(path.c_str(), "rb");
    if (!probe) {
      error = path + ": cannot open (" + std::strerror(errno) + ")";
    } else {
      std::fclose(probe);
      error = path + ": not a readable image (" + stbi_failure_reason() + ")";
    }
    return false;
  }
  image = Image(w, h);
  std::memcpy(image.rgba.data(), data, image.rgba.size());
  stbi_image_free(data);
  return true;
}

}  // namespace flurry::render
