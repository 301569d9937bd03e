#include "render/image.h"

#include <png.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <limits>

#include "io/output_file.h"

// PNG only: flurry writes PNG and compares PNG. stb_image's JPEG decoder writes past a Huffman
// table on a crafted DHT segment (fuzz/corpus/png/crash-jpeg-huffman-overflow, UBSan), and
// every decoder compiled in is one more that a file given to `flurry compare` can reach.
#define STBI_ONLY_PNG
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
  adoptPixels(data, w, h, image);
  return true;
}

bool decodeImage(const std::uint8_t* bytes, std::size_t size, const std::string& name,
                 Image& image, std::string& error) {
  // stb_image takes an int length; a larger buffer is no image it could read anyway.
  if (size > std::size_t(std::numeric_limits<int>::max())) {
    error = name + ": not a readable image (larger than 2 GB)";
    return false;
  }
  int w = 0, h = 0, channels = 0;
  stbi_uc* data = stbi_load_from_memory(bytes, int(size), &w, &h, &channels, 4);
  if (!data) {
    error = name + ": not a readable image (" + stbi_failure_reason() + ")";
    return false;
  }
  adoptPixels(data, w, h, image);
  return true;
}

}  // namespace flurry::render
