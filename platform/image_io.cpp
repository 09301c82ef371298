// PGM and PNG reading, PNG writing. libpng reports errors by longjmp out of its error
// callback, so the functions that call setjmp hold only plain C data (a POD state struct in
// the caller, malloc'd buffers): no C++ destructor is ever skipped by the jump.
#include "platform/image_io.h"

#include <png.h>
#include <sys/stat.h>

#include <cerrno>
#include <csetjmp>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "platform/atomic_file.h"
#include "platform/file_bytes.h"
#include "platform/read_limits.h"

namespace adit {
namespace {

// Longest side, in pixels, of a PGM or PNG: 52 km at 0.05 m a pixel, for long tunnel maps
// (the area is bounded by the input limit, platform/read_limits.h, checked on the header's
// width x height before anything is decoded). libpng's own default is 10^6.
constexpr long kMaxImageSide = 1 << 20;

bool is_pnm_space(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\v' || c == '\f'; }

// Skips whitespace and '#' comments (a comment runs to the end of its line).
void skip_space_and_comments(const std::string& s, std::size_t* pos) {
  while (*pos < s.size()) {
    if (is_pnm_space(s[*pos])) {
      ++*pos;
    } else if (s[*pos] == '#') {
      while (*pos < s.size() && s[*pos] != '\n' && s[*pos] != '\r') ++*pos;
    } else {
      return;
    }
  }
}

// A decimal header token; false when there is none or it exceeds `limit`.
bool read_pnm_number(const std::string& s, std::size_t* pos, long limit, long* out) {
  skip_space_and_comments(s, pos);
  const std::size_t start = *pos;
  long value = 0;
  while (*pos < s.size() && s[*pos] >= '0' && s[*pos] <= '9') {
    value = value * 10 + (s[*pos] - '0');
    if (value > limit) return false;
    ++*pos;
  }
  if (*pos == start) return false;
  // A token ends at whitespace or a comment, never inside e.g. "12x".
  if (*pos < s.size() && !is_pnm_space(s[*pos]) && s[*pos] != '#') return false;
  *out = value;
  return true;
}

// ---- PNG reading -------------------------------------------------------------------------

struct PngReadState {
  std::FILE* file;
  png_structp png;
  png_infop info;
  unsigned char* pixels;  // malloc'd, height * width * channels
  png_bytep* rows;        // malloc'd row pointers into pixels
  png_uint_32 width;
  png_uint_32 height;
  int channels;           // 1 grey, 2 grey + alpha, 3 RGB, 4 RGBA after normalisation
  std::size_t max_decoded_bytes;  // the input limit
  std::size_t decoded_bytes;      // what the header's size needs decoded
  bool too_large;
  char message[256];
  char last_warning[128];  // libpng warns with the reason, then errors with "Invalid IHDR data"
};

void png_error_to_state(png_structp png, png_const_charp message) {
  auto* state = static_cast<PngReadState*>(png_get_error_ptr(png));
  if (state->last_warning[0] != '\0') {
    std::snprintf(state->message, sizeof state->message, "%s (last warning: %s)", message, state->last_warning);
  } else {
    std::snprintf(state->message, sizeof state->message, "%s", message);
  }
  png_longjmp(png, 1);
}

void png_keep_warning(png_structp png, png_const_charp message) {
  auto* state = static_cast<PngReadState*>(png_get_error_ptr(png));
  std::snprintf(state->last_warning, sizeof state->last_warning, "%s", message);
}

void png_ignore_warning(png_structp /*png*/, png_const_charp /*message*/) {}

// Decodes into state->pixels. Only plain C data in this frame (see the file comment).
bool png_decode(PngReadState* state) {
  state->png = png_create_read_struct(PNG_LIBPNG_VER_STRING, state, png_error_to_state, png_keep_warning);
  if (state->png == nullptr) {
    std::snprintf(state->message, sizeof state->message, "out of memory");
    return false;
  }
  state->info = png_create_info_struct(state->png);
  if (state->info == nullptr) {
    std::snprintf(state->message, sizeof state->message, "out of memory");
    return false;
  }
  if (setjmp(png_jmpbuf(state->png)) != 0) return false;
  png_init_io(state->png, state->file);
  png_set_user_limits(state->png, static_cast<png_uint_32>(kMaxImageSide), static_cast<png_uint_32>(kMaxImageSide));
  // Skip every chunk but IHDR, PLTE, tRNS, IDAT and IEND unread: the others (text, ICC, gamma
  // without png_set_gamma) do not change the stored values. libpng 1.6.39 would otherwise
  // allocate and clear whatever a text chunk's length field declares, up to 2 GB, after only
  // a warning: 1.8 s for a 66-byte file (found by fuzz_png).
  png_set_keep_unknown_chunks(state->png, PNG_HANDLE_CHUNK_NEVER, nullptr, -1);
  png_read_info(state->png, state->info);
  png_set_expand(state->png);    // palette -> RGB, grey below 8 bits -> 8 bits, tRNS -> alpha
  png_set_strip_16(state->png);  // 16-bit -> 8-bit (high byte)
  png_set_interlace_handling(state->png);
  png_read_update_info(state->png, state->info);
  state->width = png_get_image_width(state->png, state->info);
  state->height = png_get_image_height(state->png, state->info);
  state->channels = png_get_channels(state->png, state->info);
  const std::size_t row_bytes = png_get_rowbytes(state->png, state->info);
  if (png_get_bit_depth(state->png, state->info) != 8 || state->channels < 1 || state->channels > 4 ||
      row_bytes != std::size_t{state->width} * static_cast<std::size_t>(state->channels)) {
    png_error(state->png, "unexpected pixel layout after normalisation to 8 bits");
  }
  // The header's size against the limit, before a pixel is decoded. What a GrayImage keeps
  // per pixel (grey, alpha, 16-bit colour sum: up to 4 bytes) is counted with the decoded rows.
  state->decoded_bytes = (row_bytes + std::size_t{4} * state->width) * state->height;
  if (state->width == 0 || state->height == 0 || state->decoded_bytes > state->max_decoded_bytes) {
    state->too_large = true;
    png_error(state->png, "image is too large");
  }
  state->pixels = static_cast<unsigned char*>(std::malloc(row_bytes * state->height));
  state->rows = static_cast<png_bytep*>(std::malloc(sizeof(png_bytep) * state->height));
  if (state->pixels == nullptr || state->rows == nullptr) png_error(state->png, "out of memory");
  for (png_uint_32 y = 0; y < state->height; ++y) state->rows[y] = state->pixels + row_bytes * y;
  png_read_image(state->png, state->rows);
  png_read_end(state->png, nullptr);
  return true;
}

// ---- PNG writing -------------------------------------------------------------------------

struct PngWriteState {
  std::FILE* file;
  png_structp png;
  png_infop info;
  png_bytep* rows;  // malloc'd row pointers into the caller's pixels
  const uint8_t* rgb;
  png_uint_32 width;
  png_uint_32 height;
  char message[256];
};

void png_write_error_to_state(png_structp png, png_const_charp message) {
  auto* state = static_cast<PngWriteState*>(png_get_error_ptr(png));
  std::snprintf(state->message, sizeof state->message, "%s", message);
  png_longjmp(png, 1);
}

bool png_encode(PngWriteState* state) {
  state->png = png_create_write_struct(PNG_LIBPNG_VER_STRING, state, png_write_error_to_state, png_ignore_warning);
  if (state->png == nullptr) {
    std::snprintf(state->message, sizeof state->message, "out of memory");
    return false;
  }
  state->info = png_create_info_struct(state->png);
  if (state->info == nullptr) {
    std::snprintf(state->message, sizeof state->message, "out of memory");
    return false;
  }
  if (setjmp(png_jmpbuf(state->png)) != 0) return false;
  png_init_io(state->png, state->file);
  png_set_IHDR(state->png, state->info, state->width, state->height, 8, PNG_COLOR_TYPE_RGB,
               PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  state->rows = static_cast<png_bytep*>(std::malloc(sizeof(png_bytep) * state->height));
  if (state->rows == nullptr) png_error(state->png, "out of memory");
  const std::size_t row_bytes = std::size_t{state->width} * 3;
  for (png_uint_32 y = 0; y < state->height; ++y) {
    // libpng's row pointers are non-const for historical reasons; writing only reads them.
    state->rows[y] = const_cast<png_bytep>(state->rgb + row_bytes * y);
  }
  png_write_info(state->png, state->info);
  png_write_image(state->png, state->rows);
  png_write_end(state->png, nullptr);
  return true;
}

}  // namespace

Expected<GrayImage> read_pgm(const std::string& path) {
  Expected<std::string> file = read_file_bytes(path);
  if (!file) return file.error();
  const std::string& s = *file;
  if (s.size() < 2 || s[0] != 'P') return make_error(path + ": not a PGM file (no 'P' magic)");
  if (s[1] != '5') {
    return make_error(path + ": PNM type 'P" + std::string(1, s[1]) +
                      "' is not supported; only binary greyscale PGM ('P5') is read");
  }
  std::size_t pos = 2;
  if (pos >= s.size() || (!is_pnm_space(s[pos]) && s[pos] != '#')) {
    return make_error(path + ": malformed PGM header after 'P5'");
  }
  long width = 0, height = 0, maxval = 0;
  if (!read_pnm_number(s, &pos, kMaxImageSide, &width) || width == 0) {
    return make_error(path + ": PGM width is missing, zero or not a number up to " + std::to_string(kMaxImageSide));
  }
  if (!read_pnm_number(s, &pos, kMaxImageSide, &height) || height == 0) {
    return make_error(path + ": PGM height is missing, zero or not a number up to " + std::to_string(kMaxImageSide));
  }
  if (!read_pnm_number(s, &pos, 65535, &maxval)) return make_error(path + ": PGM maxval is missing or malformed");
  if (maxval != 255) {
    return make_error(path + ": PGM maxval " + std::to_string(maxval) + " is not supported (only 255)");
  }
  // Exactly one whitespace byte separates maxval from the raster (a comment here would be
  // raster data: the format says no comment after maxval).
  if (pos >= s.size() || !is_pnm_space(s[pos])) return make_error(path + ": no whitespace byte after PGM maxval");
  ++pos;
  const std::size_t need = static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
  const std::size_t have = s.size() - pos;
  if (have < need) {
    return make_error(path + ": truncated PGM raster: " + std::to_string(have) + " bytes, " +
                      std::to_string(width) + "x" + std::to_string(height) + " needs " + std::to_string(need));
  }
  if (have > need) {
    return make_error(path + ": " + std::to_string(have - need) + " trailing bytes after the PGM raster");
  }
  GrayImage image;
  image.width = static_cast<int32_t>(width);
  image.height = static_cast<int32_t>(height);
  image.value.assign(s.begin() + static_cast<std::ptrdiff_t>(pos), s.end());
  return image;
}

Expected<GrayImage> read_png(const std::string& path) {
  PngReadState state{};
  state.max_decoded_bytes = static_cast<std::size_t>(max_input_bytes());
  state.file = std::fopen(path.c_str(), "rb");
  if (state.file == nullptr) return make_error(path + ": cannot open: " + std::strerror(errno));
  struct stat st {};
  if (::fstat(::fileno(state.file), &st) == 0 && S_ISREG(st.st_mode)) {
    if (Status fits = check_input_size(path, static_cast<uint64_t>(st.st_size), "file"); !fits) {
      std::fclose(state.file);
      return fits.error();
    }
  }
  const bool ok = png_decode(&state);
  if (state.png != nullptr) png_destroy_read_struct(&state.png, state.info != nullptr ? &state.info : nullptr, nullptr);
  std::fclose(state.file);
  std::free(state.rows);
  if (!ok) {
    std::free(state.pixels);
    if (state.too_large) {
      const Status fits = check_input_size(
          path, state.decoded_bytes,
          ("decoded image (" + std::to_string(state.width) + " x " + std::to_string(state.height) + ")").c_str());
      if (!fits) return fits.error();
    }
    std::string why = state.message;
    if (why.find("exceeds user limit") != std::string::npos) {
      why += " (images are read up to " + std::to_string(kMaxImageSide) + " pixels a side)";
    }
    return make_error(path + ": PNG error: " + why);
  }
  GrayImage image;
  image.width = static_cast<int32_t>(state.width);
  image.height = static_cast<int32_t>(state.height);
  const std::size_t n = std::size_t{state.width} * state.height;
  image.value.resize(n);
  // One loop per layout, so the per-pixel work has no branch on the channel count.
  const unsigned char* px = state.pixels;
  switch (state.channels) {
    case 1:
      std::memcpy(image.value.data(), px, n);
      break;
    case 2:  // grey + alpha
      image.alpha.resize(n);
      for (std::size_t i = 0; i < n; ++i, px += 2) {
        image.value[i] = px[0];
        image.alpha[i] = px[1];
      }
      break;
    case 3:  // RGB
      image.rgb_sum.resize(n);
      for (std::size_t i = 0; i < n; ++i, px += 3) {
        const unsigned sum = unsigned{px[0]} + px[1] + px[2];
        image.value[i] = static_cast<uint8_t>(sum / 3);
        image.rgb_sum[i] = static_cast<uint16_t>(sum);
      }
      break;
    default:  // 4, RGBA (png_decode refuses any other count)
      image.rgb_sum.resize(n);
      image.alpha.resize(n);
      for (std::size_t i = 0; i < n; ++i, px += 4) {
        const unsigned sum = unsigned{px[0]} + px[1] + px[2];
        image.value[i] = static_cast<uint8_t>(sum / 3);
        image.rgb_sum[i] = static_cast<uint16_t>(sum);
        image.alpha[i] = px[3];
      }
      break;
  }
  std::free(state.pixels);
  return image;
}

Expected<GrayImage> read_gray_image(const std::string& path) {
  std::FILE* file = std::fopen(path.c_str(), "rb");
  if (file == nullptr) return make_error(path + ": cannot open: " + std::strerror(errno));
  unsigned char signature[8] = {};
  const std::size_t n = std::fread(signature, 1, sizeof signature, file);
  std::fclose(file);
  if (n == sizeof signature && png_sig_cmp(signature, 0, sizeof signature) == 0) return read_png(path);
  if (n >= 2 && signature[0] == 'P') return read_pgm(path);
  return make_error(path + ": not a PGM or PNG image (unknown signature)");
}

Status write_png_rgb(const std::string& path, int32_t width, int32_t height, const uint8_t* rgb) {
  if (width <= 0 || height <= 0 || width > (1 << 20) || height > (1 << 20)) {
    return make_error(path + ": bad PNG size " + std::to_string(width) + "x" + std::to_string(height));
  }
  if (rgb == nullptr) return make_error(path + ": no pixels to write");
  PngWriteState state{};
  state.rgb = rgb;
  state.width = static_cast<png_uint_32>(width);
  state.height = static_cast<png_uint_32>(height);
  // To a temporary beside PATH (AtomicFile): a failed or partial picture is never left.
  Expected<AtomicFile> file = AtomicFile::create(path);
  if (!file) return file.error();
  state.file = file->stream();
  const bool ok = png_encode(&state);
  if (state.png != nullptr) png_destroy_write_struct(&state.png, state.info != nullptr ? &state.info : nullptr);
  std::free(state.rows);
  if (!ok) return make_error(path + ": PNG write error: " + state.message);
  return file->commit();
}

}  // namespace adit
