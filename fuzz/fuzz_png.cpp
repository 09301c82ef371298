// libFuzzer target: PNG reader (libpng, normalised to 8-bit grey + alpha), called directly
// and through the signature dispatch of read_gray_image.
#include <cstddef>
#include <cstdint>

#include "fuzz/fuzz_support.h"
#include "platform/image_io.h"

namespace {
void check(const adit::Expected<adit::GrayImage>& image) {
  if (!image) return;
  const size_t n = static_cast<size_t>(image->width) * static_cast<size_t>(image->height);
  if (image->width <= 0 || image->height <= 0 || image->value.size() != n ||
      (!image->alpha.empty() && image->alpha.size() != n)) {
    __builtin_trap();
  }
}

// Pixels and rows a PNG header may declare for the input to be decoded. A few kB of deflate
// expand to tens of millions of 1-bit pixels, or to 10^6 one-pixel rows that an interlaced
// image reads seven times; under the sanitizers either takes seconds (0.1-0.2 s in a release
// build), so such inputs only time the fuzzer out. Other PNG fuzzers cap the same way
// (go-fuzz's png example at 10^6 pixels, image-rs at 5 MB, stb at 80 MB).
constexpr uint64_t kMaxFuzzedPixels = uint64_t{1} << 20;
constexpr uint32_t kMaxFuzzedRows = uint32_t{1} << 16;

uint32_t be32(const uint8_t* p) {
  return (uint32_t{p[0]} << 24) | (uint32_t{p[1]} << 16) | (uint32_t{p[2]} << 8) | uint32_t{p[3]};
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  // IHDR's width and height follow the 8-byte signature and the chunk's length and type.
  if (size >= 24) {
    const uint32_t width = be32(data + 16), height = be32(data + 20);
    if (uint64_t{width} * height > kMaxFuzzedPixels || height > kMaxFuzzedRows) return 0;
  }
  const std::string path = adit::fuzz::write_file("input.png", data, size);
  check(adit::read_png(path));
  check(adit::read_gray_image(path));
  return 0;
}
