// libFuzzer target: map_server YAML reader (yaml-cpp). The input is the YAML text; fixed small images
// lie beside it (map.pgm, a raw-mode raw.pgm, and map.png with grey + alpha), so the seeds
// reach the pixel rules of every mode.
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>

#include "fuzz/fuzz_support.h"
#include "platform/map_server.h"

namespace {

// 4x3 P5 with grey values across the trinary/scale thresholds and raw-mode values.
const std::string& pgm_bytes() {
  static const std::string bytes = [] {
    std::string s = "P5\n# fuzz fixture\n4 3\n255\n";
    const unsigned char px[12] = {0, 50, 100, 255, 128, 160, 200, 254, 10, 90, 101, 255};
    s.append(reinterpret_cast<const char*>(px), sizeof px);
    return s;
  }();
  return bytes;
}

// A 3x2 8-bit grey + alpha PNG (colour type 4, zlib-compressed, one filter byte a row).
const unsigned char kPng[] = {
    0x89, 0x50, 0x4e, 0x47, 0x0d, 0x0a, 0x1a, 0x0a, 0x00, 0x00, 0x00, 0x0d, 0x49, 0x48, 0x44,
    0x52, 0x00, 0x00, 0x00, 0x03, 0x00, 0x00, 0x00, 0x02, 0x08, 0x04, 0x00, 0x00, 0x00, 0x37,
    0x7d, 0xae, 0x91, 0x00, 0x00, 0x00, 0x16, 0x49, 0x44, 0x41, 0x54, 0x78, 0xda, 0x63, 0x60,
    0xf8, 0xdf, 0xd0, 0xf0, 0x9f, 0x81, 0xc1, 0xe6, 0xff, 0x89, 0xff, 0x72, 0xff, 0x00, 0x2d,
    0x33, 0x07, 0x1d, 0x55, 0xac, 0x78, 0xc5, 0x00, 0x00, 0x00, 0x00, 0x49, 0x45, 0x4e, 0x44,
    0xae, 0x42, 0x60, 0x82};

// A 2x2 P5 that raw mode accepts (values 0..100 and 255).
const std::string& raw_pgm_bytes() {
  static const std::string bytes = [] {
    std::string s = "P5 2 2 255\n";
    const unsigned char px[4] = {0, 37, 100, 255};
    s.append(reinterpret_cast<const char*>(px), sizeof px);
    return s;
  }();
  return bytes;
}

bool touches_special_files(const uint8_t* data, size_t size) {
  // The YAML names the image path; keep the fuzzer away from devices and procfs, whose
  // reads can block or never end (a property of the path, not of the parser).
  const std::string text(reinterpret_cast<const char*>(data), size);
  return text.find("/dev") != std::string::npos || text.find("/proc") != std::string::npos ||
         text.find("/sys") != std::string::npos;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const bool fixtures = [] {
    adit::fuzz::write_file("map.pgm", pgm_bytes());
    adit::fuzz::write_file("map.png", kPng, sizeof kPng);
    adit::fuzz::write_file("raw.pgm", raw_pgm_bytes());
    return true;
  }();
  (void)fixtures;
  if (touches_special_files(data, size)) return 0;
  const std::string path = adit::fuzz::write_file("map.yaml", data, size);
  adit::Expected<adit::OccupancyMap2D> map = adit::load_map_server(path);
  if (map) {
    if (map->occupancy.size() != map->shape.voxels()) __builtin_trap();
    for (uint8_t v : map->occupancy) {
      if (v > 100 && v != 255) __builtin_trap();  // adit occupancy is 0..100 or 255
    }
  }
  return 0;
}
