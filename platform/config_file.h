#pragma once
// ConfigBinder: the one loader of adit's config file, TOML parsed by toml++ (README,
// "Libraries and why"); what the binder adds is the checking against registered fields:
//   # comment                      [section] or [section.sub] headers
//   [threshold]                    key = value, the key's full name is "section.key"
//   occupied_above = 70            values: decimal integer, float (1.5, 2e-3, inf), bool,
//   unknown_is_occupied = false    string (any TOML string form); also TOML's inline tables
//                                  and dotted keys. toml++'s parse errors are explained in
//                                  the key's terms (diagnose()).
//
// The caller registers typed fields of its config structs by dotted name, with a range;
// loading starts from the fields' current values (the structs' in-class defaults), so a key
// missing from the file keeps its value. Rejected, with file:line and the key, value and
// range: unknown keys, wrong types, out-of-range values, NaN, duplicate keys or sections,
// malformed lines, non-ASCII bytes. A load that fails changes no field. Integer literals are accepted for
// float fields; float literals are not accepted for integer fields.
//
// Start-up only (allocates, not thread-safe). The registered pointers must outlive the binder.
#include <cstdint>
#include <functional>
#include <string>
#include <type_traits>
#include <vector>

#include "memory/expected.h"

namespace adit {

class ConfigBinder {
 public:
  // Integer field of any type up to 64-bit signed or 32-bit unsigned; min <= value <= max.
  template <class T, std::enable_if_t<std::is_integral_v<T> && !std::is_same_v<T, bool>, int> = 0>
  void add(const std::string& key, T* field, T min, T max) {
    static_assert(sizeof(T) < sizeof(int64_t) || std::is_signed_v<T>, "64-bit unsigned not supported");
    add_integer(key, static_cast<int64_t>(min), static_cast<int64_t>(max),
                [field](int64_t v) { *field = static_cast<T>(v); },
                [field] { return static_cast<int64_t>(*field); });
  }
  // Float field (double or float); min <= value <= max; NaN is always rejected.
  void add(const std::string& key, double* field, double min, double max);
  void add(const std::string& key, float* field, float min, float max);
  void add_bool(const std::string& key, bool* field);
  // String field; with `allowed` non-empty, the value must be one of them.
  void add_string(const std::string& key, std::string* field, std::vector<std::string> allowed = {});

  // Parses and validates the whole file, then applies it. Errors: "FILE:LINE: ...".
  Status load_file(const std::string& path);
  // The same on text in memory; `name` stands for the file name in errors.
  Status load_string(const std::string& text, const std::string& name = "<config>");

  // Every registered field with its current value, as a file that load_string accepts,
  // grouped by section in registration order, each line commented with its range.
  std::string dump() const;

  // The registered keys, in registration order.
  std::vector<std::string> keys() const;

 private:
  enum class Type : uint8_t { kInteger, kFloat, kBool, kString };
  struct Field {
    std::string key;
    Type type = Type::kInteger;
    int64_t int_min = 0, int_max = 0;
    double float_min = 0.0, float_max = 0.0;
    std::vector<std::string> allowed;
    std::function<void(int64_t)> set_int;
    std::function<int64_t()> get_int;
    std::function<void(double)> set_float;
    std::function<double()> get_float;
    bool* bool_field = nullptr;
    std::string* string_field = nullptr;
  };
  void add_integer(const std::string& key, int64_t min, int64_t max,
                   std::function<void(int64_t)> set, std::function<int64_t()> get);
  void add_field(Field field);
  const Field* find(const std::string& key) const;
  // A toml++ parse error at `line`, in the config's terms (key, value as written, type).
  std::string diagnose(const std::string& name, const std::string& text, std::size_t line,
                       const std::string& description) const;
  std::string unknown_key_message(const std::string& where, const std::string& full) const;

  std::vector<Field> fields_;
  std::string registration_error_;  // a programming error, reported by every load
};

}  // namespace adit
