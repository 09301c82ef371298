// .npy reader and writer (NumPy format description, numpy/lib/format.py).
// The file is read whole: the arrays adit handles are at most a few hundred MB, and
// reading once lets the size check be exact (no truncated data, no trailing bytes).
#include "platform/npy.h"

#include <cctype>
#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include "platform/atomic_file.h"
#include "platform/file_bytes.h"

namespace adit {
namespace {

constexpr char kMagic[] = "\x93NUMPY";
constexpr std::size_t kMagicSize = 6;
// numpy itself refuses headers above 10000 bytes unless told otherwise; a shape dict is
// under 200 bytes, so anything much longer is a corrupt or hostile file.
constexpr std::size_t kMaxHeaderBytes = 65535;

// The header dict is a Python literal, e.g. {'descr': '<f4', 'fortran_order': False,
// 'shape': (3, 4), }. This parser accepts exactly the three keys, in any order, with any
// whitespace, single or double quotes, and an optional trailing comma.
struct HeaderParser {
  const std::string& text;
  std::size_t pos = 0;

  void skip_ws() {
    while (pos < text.size() && (text[pos] == ' ' || text[pos] == '\t' || text[pos] == '\n' ||
                                 text[pos] == '\r')) {
      ++pos;
    }
  }
  bool eat(char c) {
    skip_ws();
    if (pos < text.size() && text[pos] == c) {
      ++pos;
      return true;
    }
    return false;
  }
  bool string_literal(std::string* out) {
    skip_ws();
    if (pos >= text.size() || (text[pos] != '\'' && text[pos] != '"')) return false;
    const char quote = text[pos++];
    const std::size_t end = text.find(quote, pos);
    if (end == std::string::npos) return false;
    *out = text.substr(pos, end - pos);
    pos = end + 1;
    return true;
  }
  bool word(std::string* out) {
    skip_ws();
    const std::size_t start = pos;
    while (pos < text.size() && std::isalnum(static_cast<unsigned char>(text[pos])) != 0) ++pos;
    *out = text.substr(start, pos - start);
    return !out->empty();
  }
  // A tuple of non-negative integers: (), (3,), (3, 4), (3, 4, 5). Negative numbers are
  // read too, so that the error can say "negative" rather than "malformed".
  bool tuple(std::vector<long long>* out, std::string* why) {
    if (!eat('(')) return false;
    out->clear();
    for (;;) {
      if (eat(')')) return true;
      skip_ws();
      bool negative = false;
      if (pos < text.size() && text[pos] == '-') {
        negative = true;
        ++pos;
      }
      if (pos >= text.size() || std::isdigit(static_cast<unsigned char>(text[pos])) == 0) return false;
      long long value = 0;
      while (pos < text.size() && std::isdigit(static_cast<unsigned char>(text[pos])) != 0) {
        value = value * 10 + (text[pos] - '0');
        ++pos;
        if (value > std::numeric_limits<int32_t>::max()) {
          *why = "has a dimension above 2^31 - 1";
          return false;
        }
      }
      out->push_back(negative ? -value : value);
      if (eat(')')) return true;
      if (!eat(',')) return false;
    }
  }
};

struct NpyHeader {
  std::string descr;
  GridShape shape{};
  std::size_t data_offset = 0;
};

Expected<NpyHeader> parse_header(const std::string& path, const std::string& bytes) {
  if (bytes.size() < kMagicSize + 2 || std::memcmp(bytes.data(), kMagic, kMagicSize) != 0) {
    return make_error(path + ": not a .npy file (bad magic)");
  }
  const auto major = static_cast<unsigned char>(bytes[6]);
  const auto minor = static_cast<unsigned char>(bytes[7]);
  if ((major != 1 && major != 2 && major != 3) || minor != 0) {
    return make_error(path + ": unsupported .npy version " + std::to_string(major) + "." +
                      std::to_string(minor) + " (1.0, 2.0 and 3.0 are read)");
  }
  const std::size_t len_bytes = major == 1 ? 2 : 4;
  if (bytes.size() < 8 + len_bytes) return make_error(path + ": truncated .npy header");
  std::size_t header_len = 0;
  for (std::size_t i = 0; i < len_bytes; ++i) {
    header_len |= static_cast<std::size_t>(static_cast<unsigned char>(bytes[8 + i])) << (8 * i);
  }
  if (header_len > kMaxHeaderBytes) {
    return make_error(path + ": header length " + std::to_string(header_len) +
                      " is too long (at most " + std::to_string(kMaxHeaderBytes) + ")");
  }
  const std::size_t header_start = 8 + len_bytes;
  if (bytes.size() < header_start + header_len) return make_error(path + ": truncated .npy header");
  const std::string text = bytes.substr(header_start, header_len);

  HeaderParser p{text};
  NpyHeader header;
  header.data_offset = header_start + header_len;
  bool have_descr = false, have_order = false, have_shape = false;
  std::vector<long long> dims;
  if (!p.eat('{')) return make_error(path + ": malformed header: expected '{'");
  for (;;) {
    if (p.eat('}')) break;
    std::string key;
    if (!p.string_literal(&key)) return make_error(path + ": malformed header: expected a quoted key");
    if (!p.eat(':')) return make_error(path + ": malformed header: expected ':' after '" + key + "'");
    if (key == "descr") {
      if (have_descr) return make_error(path + ": malformed header: duplicate key 'descr'");
      if (!p.string_literal(&header.descr)) {
        return make_error(path + ": malformed header: 'descr' is not a string (structured dtypes are not read)");
      }
      have_descr = true;
    } else if (key == "fortran_order") {
      if (have_order) return make_error(path + ": malformed header: duplicate key 'fortran_order'");
      std::string value;
      if (!p.word(&value) || (value != "True" && value != "False")) {
        return make_error(path + ": malformed header: 'fortran_order' is not True or False");
      }
      if (value == "True") return make_error(path + ": fortran_order True is not supported (C order only)");
      have_order = true;
    } else if (key == "shape") {
      if (have_shape) return make_error(path + ": malformed header: duplicate key 'shape'");
      std::string why;
      if (!p.tuple(&dims, &why)) {
        return make_error(path + ": malformed header: 'shape' " + (why.empty() ? "is not a tuple of integers" : why));
      }
      have_shape = true;
    } else {
      return make_error(path + ": malformed header: unknown key '" + key + "'");
    }
    if (p.eat('}')) break;
    if (!p.eat(',')) return make_error(path + ": malformed header: expected ',' or '}' after '" + key + "'");
  }
  p.skip_ws();
  if (p.pos != text.size()) return make_error(path + ": malformed header: text after the closing '}'");
  if (!have_descr) return make_error(path + ": malformed header: missing 'descr'");
  if (!have_order) return make_error(path + ": malformed header: missing 'fortran_order'");
  if (!have_shape) return make_error(path + ": malformed header: missing 'shape'");

  std::string shape_text = "(";
  for (std::size_t i = 0; i < dims.size(); ++i) shape_text += (i ? ", " : "") + std::to_string(dims[i]);
  shape_text += ")";
  if (dims.size() != 2 && dims.size() != 3) {
    return make_error(path + ": shape " + shape_text + " has " + std::to_string(dims.size()) +
                      " dimensions; only 2D (ny, nx) and 3D (nz, ny, nx) are read");
  }
  for (long long d : dims) {
    if (d < 0) return make_error(path + ": shape " + shape_text + " has a negative dimension");
    if (d == 0) return make_error(path + ": shape " + shape_text + " has a zero dimension (empty array)");
  }
  if (dims.size() == 2) {
    header.shape = GridShape{static_cast<int32_t>(dims[1]), static_cast<int32_t>(dims[0]), 1};
  } else {
    header.shape = GridShape{static_cast<int32_t>(dims[2]), static_cast<int32_t>(dims[1]),
                             static_cast<int32_t>(dims[0])};
  }
  return header;
}

// Checks that the data is exactly voxels * item_size bytes after the header.
Status check_data_size(const std::string& path, const std::string& bytes, const NpyHeader& header,
                       std::size_t item_size) {
  const std::size_t have = bytes.size() - header.data_offset;
  // Each dimension is below 2^31, so nx * ny fits in 64 bits but the third factor may wrap.
  const std::size_t voxels = header.shape.voxels();
  if (voxels / static_cast<std::size_t>(header.shape.nx) / static_cast<std::size_t>(header.shape.ny) !=
          static_cast<std::size_t>(header.shape.nz) ||
      voxels > std::numeric_limits<std::size_t>::max() / item_size) {
    return make_error(path + ": shape is too large");
  }
  const std::size_t need = voxels * item_size;
  if (have < need) {
    return make_error(path + ": truncated data: " + std::to_string(have) + " bytes, shape needs " +
                      std::to_string(need));
  }
  if (have > need) {
    return make_error(path + ": " + std::to_string(have - need) + " trailing bytes after the data");
  }
  return {};
}

Expected<NpyHeader> open_npy(const std::string& path, std::string* bytes) {
  Expected<std::string> file = read_file_bytes(path);
  if (!file) return file.error();
  *bytes = std::move(*file);
  return parse_header(path, *bytes);
}

Status write_npy(const std::string& path, GridShape shape, const char* descr, const void* data,
                 std::size_t item_size) {
  if (shape.empty()) {
    return make_error(path + ": cannot write an empty shape (" + std::to_string(shape.nx) + ", " +
                      std::to_string(shape.ny) + ", " + std::to_string(shape.nz) + ")");
  }
  if (data == nullptr) return make_error(path + ": no data to write");
  std::string dict = std::string("{'descr': '") + descr + "', 'fortran_order': False, 'shape': (";
  if (shape.nz != 1) dict += std::to_string(shape.nz) + ", ";
  dict += std::to_string(shape.ny) + ", " + std::to_string(shape.nx) + "), }";
  // As numpy: pad with spaces and end with '\n' so that magic + version + length + header
  // is a multiple of 64 bytes, which keeps the data aligned for memory mapping.
  const std::size_t prefix = 10;  // version 1.0: 6 magic + 2 version + 2 length
  std::size_t total = prefix + dict.size() + 1;
  total = (total + 63) / 64 * 64;
  dict.append(total - prefix - dict.size() - 1, ' ');
  dict += '\n';
  const std::size_t header_len = dict.size();  // < 200, fits version 1.0's 16-bit length

  std::string head(kMagic, kMagicSize);
  head += '\x01';
  head += '\x00';
  head += static_cast<char>(header_len & 0xff);
  head += static_cast<char>((header_len >> 8) & 0xff);
  head += dict;

  // To a temporary beside PATH, renamed over it only when every byte is written.
  Expected<AtomicFile> file = AtomicFile::create(path);
  if (!file) return file.error();
  if (Status w = file->write(head); !w) return w;
  if (Status w = file->write(std::string_view(static_cast<const char*>(data), shape.voxels() * item_size)); !w) return w;
  return file->commit();
}

static_assert(sizeof(float) == 4 && std::numeric_limits<float>::is_iec559, "float32 must be IEEE 754");

bool host_is_little_endian() {
  const uint16_t probe = 1;
  unsigned char first = 0;
  std::memcpy(&first, &probe, 1);
  return first == 1;
}

}  // namespace

Expected<NpyU8> read_npy_u8(const std::string& path) {
  std::string bytes;
  Expected<NpyHeader> header = open_npy(path, &bytes);
  if (!header) return header.error();
  if (header->descr != "|u1" && header->descr != "<u1") {
    return make_error(path + ": dtype '" + header->descr + "' is not uint8 ('|u1')");
  }
  if (Status ok = check_data_size(path, bytes, *header, 1); !ok) return ok.error();
  NpyU8 out;
  out.shape = header->shape;
  out.data.assign(bytes.begin() + static_cast<std::ptrdiff_t>(header->data_offset), bytes.end());
  return out;
}

Expected<std::vector<float>> read_npy_f32(const std::string& path, GridShape* shape_out) {
  std::string bytes;
  Expected<NpyHeader> header = open_npy(path, &bytes);
  if (!header) return header.error();
  if (header->descr == ">f4") return make_error(path + ": dtype '>f4' is big-endian; only '<f4' is read");
  if (header->descr != "<f4" && !(header->descr == "=f4" && host_is_little_endian())) {
    return make_error(path + ": dtype '" + header->descr + "' is not float32 ('<f4')");
  }
  if (!host_is_little_endian()) return make_error(path + ": '<f4' on a big-endian host is not supported");
  if (Status ok = check_data_size(path, bytes, *header, 4); !ok) return ok.error();
  std::vector<float> out(header->shape.voxels());
  std::memcpy(out.data(), bytes.data() + header->data_offset, out.size() * sizeof(float));
  if (shape_out != nullptr) *shape_out = header->shape;
  return out;
}

Status write_npy_f32(const std::string& path, GridShape shape, const float* data) {
  if (!host_is_little_endian()) return make_error(path + ": '<f4' on a big-endian host is not supported");
  return write_npy(path, shape, "<f4", data, sizeof(float));
}

Status write_npy_u8(const std::string& path, GridShape shape, const uint8_t* data) {
  return write_npy(path, shape, "|u1", data, 1);
}

}  // namespace adit
