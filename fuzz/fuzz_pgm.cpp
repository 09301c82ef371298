// libFuzzer target: binary PGM (P5) reader.
#include <cstddef>
#include <cstdint>

#include "fuzz/fuzz_support.h"
#include "platform/image_io.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = adit::fuzz::write_file("input.pgm", data, size);
  adit::Expected<adit::GrayImage> image = adit::read_pgm(path);
  if (image && (image->width <= 0 || image->height <= 0 ||
                image->value.size() != static_cast<size_t>(image->width) * static_cast<size_t>(image->height))) {
    __builtin_trap();
  }
  return 0;
}
