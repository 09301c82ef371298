#pragma once
// 8-bit images for map loading and pictures: binary PGM (P5, maxval 255) and PNG (libpng).
// Start-up / tool use only: these allocate and do I/O. Thread-safety: reentrant.
#include <cstdint>
#include <string>
#include <vector>

#include "memory/expected.h"

namespace adit {

// A grey image, row-major with row 0 at the top (as stored in the file).
struct GrayImage {
  int32_t width = 0;
  int32_t height = 0;
  // Grey value per pixel. Colour images give floor((R + G + B) / 3), palette images their
  // expanded colour's; alpha is not averaged in. For exact averages use rgb_sum.
  std::vector<uint8_t> value;
  // R + G + B per pixel for colour (RGB, RGBA, palette) images; empty for grey images. map_server
  // averages in double precision (nav2 map_io), which floor-averaged `value` cannot reproduce.
  std::vector<uint16_t> rgb_sum;
  // Alpha per pixel, 255 = opaque. Empty when the file has no alpha channel and no tRNS chunk.
  std::vector<uint8_t> alpha;
};

// Binary PGM: "P5", width, height, maxval 255, separated by whitespace with '#' comments
// (to end of line) allowed between tokens, then exactly one whitespace byte and
// width * height bytes. Rejects other magics (P2, P6, ...), maxval != 255, truncated data
// and trailing bytes, naming the file and what is wrong.
Expected<GrayImage> read_pgm(const std::string& path);

// PNG of any colour type and bit depth, normalised to 8 bits (palette and low-bit grey
// expanded, 16-bit stripped to the high byte, tRNS turned into alpha). No gamma correction:
// the stored values are used, as map_server does.
Expected<GrayImage> read_png(const std::string& path);

// Chooses read_pgm or read_png from the file's first bytes (its signature).
Expected<GrayImage> read_gray_image(const std::string& path);

// Writes an 8-bit RGB PNG; `rgb` holds width * height * 3 bytes, row 0 at the top.
Status write_png_rgb(const std::string& path, int32_t width, int32_t height, const uint8_t* rgb);

}  // namespace adit
