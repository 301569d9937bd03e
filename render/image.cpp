#include "render/image.h"

#include <png.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <limits>
#include <vector>

#include "io/output_file.h"

// PNG only: flurry writes PNG and compares PNG. stb_image's JPEG decoder writes past a Huffman
// table on a crafted DHT segment (fuzz/corpus/png/crash-jpeg-huffman-overflow, UBSan), and
// every decoder compiled in is one more that a file given to `flurry compare` can reach.
#define STBI_ONLY_PNG
#define STBI_NO_STDIO  // readImage reads the file itself, so both paths drop empty IDATs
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

// Moves stb_image's RGBA8 pixels into an Image and frees them.
void adoptPixels(stbi_uc* data, int w, int h, Image& image) {
  image = Image(w, h);
  std::memcpy(image.rgba.data(), data, image.rgba.size());
  stbi_image_free(data);
}

// The PNG's chunks less every IDAT of length 0; anything else (no PNG signature, a truncated
// chunk) is kept as it is, for stb_image to refuse. stb_image copies an empty IDAT that comes
// before any image data into its not yet allocated buffer, memcpy(NULL, p, 0) (UBSan: the
// fuzz finding fuzz/corpus/png/crash-png-empty-idat): undefined, and a compiler may assume
// the buffer non-null from then on. An empty IDAT holds no data, so no image changes.
std::vector<std::uint8_t> withoutEmptyIdat(const std::uint8_t* bytes, std::size_t size) {
  static const std::uint8_t kSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  if (size < 8 || std::memcmp(bytes, kSignature, 8) != 0) return {bytes, bytes + size};
  std::vector<std::uint8_t> out(bytes, bytes + 8);
  std::size_t at = 8;
  while (size - at >= 12) {  // length, type, CRC: a chunk is at least 12 bytes
    const std::uint8_t* c = bytes + at;
    const std::size_t length = std::size_t(c[0]) << 24 | c[1] << 16 | c[2] << 8 | c[3];
    const std::size_t whole = std::min(size - at, 12 + length);
    if (length != 0 || std::memcmp(c + 4, "IDAT", 4) != 0) out.insert(out.end(), c, c + whole);
    at += whole;
  }
  out.insert(out.end(), bytes + at, bytes + size);
  return out;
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
  std::FILE* file = std::fopen(path.c_str(), "rb");
  if (!file) {
    error = path + ": cannot open (" + std::strerror(errno) + ")";
    return false;
  }
  std::vector<std::uint8_t> bytes;
  std::uint8_t chunk[1 << 16];
  std::size_t got = 0;
  while ((got = std::fread(chunk, 1, sizeof chunk, file)) > 0)
    bytes.insert(bytes.end(), chunk, chunk + got);
  const bool failed = std::ferror(file);
  const int readErrno = errno;
  std::fclose(file);
  if (failed) {
    error = path + ": cannot read (" + std::strerror(readErrno) + ")";
    return false;
  }
  return decodeImage(bytes.data(), bytes.size(), path, image, error);
}

bool decodeImage(const std::uint8_t* bytes, std::size_t size, const std::string& name,
                 Image& image, std::string& error) {
  // stb_image takes an int length; a larger buffer is no image it could read anyway.
  if (size > std::size_t(std::numeric_limits<int>::max())) {
    error = name + ": not a readable image (larger than 2 GB)";
    return false;
  }
  const std::vector<std::uint8_t> png = withoutEmptyIdat(bytes, size);
  int w = 0, h = 0, channels = 0;
  stbi_uc* data = stbi_load_from_memory(png.data(), int(png.size()), &w, &h, &channels, 4);
  if (!data) {
    error = name + ": not a readable image (" + stbi_failure_reason() + ")";
    return false;
  }
  adoptPixels(data, w, h, image);
  return true;
}

}  // namespace flurry::render
