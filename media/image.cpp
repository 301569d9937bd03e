#include "media/image.h"

#include <png.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <limits>
#include <vector>

#include "io/output_file.h"

// PNG only: flurry writes PNG and compares PNG. stb_image's JPEG decoder writes past a Huffman
// table on a crafted DHT segment (fuzz/corpus/png/crash-jpeg-huffman-overflow, UBSan), and
// every decoder compiled in is one more that a file given to `flurry compare` can reach.
#define STBI_ONLY_PNG
#define STBI_NO_STDIO  // readImage reads the file itself, so both paths go through preparePng
#define STB_IMAGE_IMPLEMENTATION
#define STBI_FAILURE_USERMSG
#include <stb/stb_image.h>

namespace flurry::media {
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

// The PNG's chunks, checked and cleaned before stb_image sees them (fuzz findings, which the
// fuzz lane replays from fuzz/corpus/png/):
// - every IDAT of length 0 is dropped: stb_image copies one that comes before any image data
//   into its unallocated buffer, memcpy(NULL, p, 0) (UBSan, crash-png-empty-idat), undefined,
//   and a compiler may take the buffer for non-null from then on. It holds no data, so no image
//   changes. That holds for the last chunk too when its CRC is cut off (length and type are
//   enough for stb_image: crash-png-empty-idat-cut-crc).
// - a chunk whose data runs past the end of the file is refused: stb_image first grows its
//   buffer to the declared length, up to 2 GB for a 189-byte file (oom-png-idat-length).
// Bytes without the PNG signature, and a tail shorter than a length and a type, pass for
// stb_image to judge.
bool preparePng(const std::uint8_t* bytes, std::size_t size, std::vector<std::uint8_t>& out,
                std::string& why) {
  static const std::uint8_t kSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  if (size < 8 || std::memcmp(bytes, kSignature, 8) != 0) {
    out.assign(bytes, bytes + size);
    return true;
  }
  out.assign(bytes, bytes + 8);
  std::size_t at = 8;
  while (size - at >= 8) {  // length and type; the CRC may be cut off: stb_image reads it as 0
    const std::uint8_t* c = bytes + at;
    const std::size_t length = std::size_t(c[0]) << 24 | c[1] << 16 | c[2] << 8 | c[3];
    if (length > size - at - 8) {
      std::string type(c + 4, c + 8);
      for (char& ch : type) ch = std::isalpha(static_cast<unsigned char>(ch)) ? ch : '?';
      why = "chunk " + type + " of " + std::to_string(length) + " bytes at byte " +
            std::to_string(at) + " runs past the end of the file";
      return false;
    }
    const std::size_t whole = std::min(size - at, 12 + length);
    if (length != 0 || std::memcmp(c + 4, "IDAT", 4) != 0) out.insert(out.end(), c, c + whole);
    at += whole;
  }
  out.insert(out.end(), bytes + at, bytes + size);
  return true;
}

// The most pixels an input may declare: the renderer's largest frame, 16384 x 16384.
constexpr std::uint64_t kMaxImagePixels = 16384ull * 16384;
// deflate's best ratio is 1032:1, so a PNG's data cannot hold more than that many bytes of
// pixels per byte of file (plus its headers).
constexpr std::uint64_t kDeflateRatio = 1032;

// Refuses, from the IHDR chunk and before stb allocates anything, a PNG that declares more
// pixels than flurry renders or than its bytes could hold (a 1 MB PNG declaring 16000 x 16000
// made compare take 3.1 GB and 57 s). Bytes without an IHDR are left to stb to judge.
bool plausibleSize(const std::uint8_t* bytes, std::size_t size, std::string& why) {
  if (size < 26 || std::memcmp(bytes + 12, "IHDR", 4) != 0) return true;
  auto be = [&](std::size_t at) {
    return std::uint64_t(bytes[at]) << 24 | std::uint64_t(bytes[at + 1]) << 16 |
           std::uint64_t(bytes[at + 2]) << 8 | std::uint64_t(bytes[at + 3]);
  };
  static const std::uint64_t channelsOfType[7] = {1, 0, 3, 1, 2, 0, 4};  // by colour type
  const std::uint64_t w = be(16), h = be(20), pixels = w * h;
  const std::uint64_t channels = bytes[25] < 7 ? channelsOfType[bytes[25]] : 4;
  const std::string declared =
      "declares " + std::to_string(w) + "x" + std::to_string(h) + " pixels";
  if (pixels > kMaxImagePixels) {
    why = declared + ", more than flurry reads (16384x16384)";
    return false;
  }
  if (pixels * channels > kDeflateRatio * std::uint64_t(size) + 65536) {
    why = declared + ", more than its " + std::to_string(size) +
          " bytes can hold; the file is damaged or truncated";
    return false;
  }
  return true;
}

}  // namespace

Status writePng(const Image& image, const std::string& path) {
  io::OutputFile file(path);
  if (!file.ok()) return file.error();
  const char* message = "";
  if (!encodePng(image, file.file(), &message))  // the temporary goes with `file`
    return ioError(path + ": writing the PNG failed (" + message + ")");
  return file.commit();
}

Result<Image> readImage(const std::string& path) {
  // A PNG of the largest image flurry takes (16384 x 16384 RGBA) stored uncompressed is 1 GiB.
  Result<std::vector<unsigned char>> bytes = io::readFile(path, io::kMaxInputBytes, "PNG image");
  if (!bytes) return Error{ErrorKind::Unreadable, bytes.error().message, {}};
  return decodeImage(bytes->data(), bytes->size(), path);
}

Result<Image> decodeImage(const std::uint8_t* bytes, std::size_t size, const std::string& name) {
  auto unreadable = [&](const std::string& why) {
    return Error{ErrorKind::Unreadable, name + ": not a readable image (" + why + ")", {}};
  };
  // stb_image takes an int length; a larger buffer is no image it could read anyway.
  if (size > std::size_t(std::numeric_limits<int>::max())) return unreadable("larger than 2 GB");
  std::vector<std::uint8_t> png;
  std::string why;
  if (!plausibleSize(bytes, size, why) || !preparePng(bytes, size, png, why))
    return unreadable(why);
  int w = 0, h = 0, channels = 0;
  stbi_uc* data = stbi_load_from_memory(png.data(), int(png.size()), &w, &h, &channels, 4);
  if (!data) return unreadable(stbi_failure_reason());
  Image image;
  adoptPixels(data, w, h, image);
  return image;
}

}  // namespace flurry::media
