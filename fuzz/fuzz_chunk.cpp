// The chunk record reader (bake::readChunkRecord: flurry's JSON reader and every field check) on
// arbitrary bytes as a chunk_A_B.json: a record or an error naming the file, never a crash, an
// uncaught exception or a sanitizer report.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "bake/chunk_record.h"
#include "fuzz_file.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = flurry::fuzz::writeInput(data, size, "chunk_0_4.json");
  auto record = flurry::bake::readChunkRecord(path);
  if (record) return 0;
  const std::string message = record.error().text();
  if (message.find(path) == std::string::npos) {
    std::fprintf(stderr, "fuzz_chunk: error without the file's name: '%s'\n", message.c_str());
    std::abort();
  }
  return 0;
}
