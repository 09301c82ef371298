#pragma once
// The JSON tree of the files adit writes itself (run summaries, monitor lines), used
// by `adit profile` and `adit soak`; parsed by nlohmann-json (platform/json_io.h:
// duplicate keys rejected). Numbers are doubles (exact for integers up to 2^53).
// Tool use only: allocates. Thread-safety: reentrant.
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "memory/expected.h"
#include "platform/json_io.h"

namespace adit::cli {

struct JsonValue {
  enum class Kind { kNull, kBool, kNumber, kString, kArray, kObject };
  Kind kind = Kind::kNull;
  bool boolean = false;
  double number = 0.0;
  std::string text;
  std::vector<JsonValue> items;                 // kArray
  std::map<std::string, JsonValue> members;     // kObject

  // Member lookup along a dotted path ("latency_ms.frame.p99"); nullptr when absent.
  const JsonValue* find(const std::string& dotted_path) const;
  // The number at the path, or `fallback` when absent or not a number.
  double number_at(const std::string& dotted_path, double fallback = 0.0) const;
};

// Parses one JSON document (trailing whitespace allowed). Errors name the byte offset.
Expected<JsonValue> parse_json(const std::string& text);
// Compact JSON text of a value (nlohmann-json's; non-finite numbers as null).
std::string to_json_text(const JsonValue& v);
// The value as an nlohmann document, for files built from parts of a read one.
Json as_json(const JsonValue& v);
// Reads and parses a file; errors name the file.
Expected<JsonValue> read_json_file(const std::string& path);

}  // namespace adit::cli
