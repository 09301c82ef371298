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
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = adit::fuzz::write_file("input.png", data, size);
  check(adit::read_png(path));
  check(adit::read_gray_image(path));
  return 0;
}
