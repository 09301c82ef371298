#include "platform/config_file.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <set>
#include <sstream>
#include <utility>
#include <variant>

#include <toml++/toml.h>

#include "platform/file_bytes.h"
#include "platform/printable.h"

namespace adit {
namespace {

bool is_name_char(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' ||
         c == '-';
}

// A dotted bare name: parts of [A-Za-z0-9_-]+ joined by single dots.
bool valid_dotted_name(const std::string& name) {
  if (name.empty() || name.front() == '.' || name.back() == '.') return false;
  char prev = '.';
  for (char c : name) {
    if (c == '.') {
      if (prev == '.') return false;
    } else if (!is_name_char(c)) {
      return false;
    }
    prev = c;
  }
  return true;
}

std::string trim(const std::string& s) {
  std::size_t b = 0, e = s.size();
  while (b < e && (s[b] == ' ' || s[b] == '\t' || s[b] == '\r')) ++b;
  while (e > b && (s[e - 1] == ' ' || s[e - 1] == '\t' || s[e - 1] == '\r')) --e;
  return s.substr(b, e - b);
}

// Shortest %.Ng that reads back to the same double, always looking like a float.
std::string format_float(double v) {
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  if (std::isnan(v)) return "nan";
  char buf[64];
  for (int precision = 6; precision <= 17; ++precision) {
    std::snprintf(buf, sizeof buf, "%.*g", precision, v);
    if (std::strtod(buf, nullptr) == v) break;
  }
  std::string s = buf;
  if (s.find_first_of(".e") == std::string::npos) s += ".0";
  return s;
}

std::string quote(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\t': out += "\\t"; break;
      case '\r': out += "\\r"; break;
      default:
        // TOML allows no other control character in a basic string: \uXXXX.
        if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) {
          char buf[8];
          std::snprintf(buf, sizeof buf, "\\u%04x", static_cast<unsigned>(static_cast<unsigned char>(c)));
          out += buf;
        } else {
          out += c;
        }
    }
  }
  return out + "\"";
}

std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0u : 1u)});
      diag = up;
    }
  }
  return row[b.size()];
}

std::string section_of(const std::string& key) {
  const std::size_t dot = key.rfind('.');
  return dot == std::string::npos ? std::string() : key.substr(0, dot);
}

}  // namespace

void ConfigBinder::add_field(Field field) {
  if (!registration_error_.empty()) return;
  if (!valid_dotted_name(field.key)) {
    registration_error_ = "config: invalid key name '" + field.key + "' registered";
    return;
  }
  for (const Field& f : fields_) {
    if (f.key == field.key) {
      registration_error_ = "config: key '" + field.key + "' registered twice";
      return;
    }
    const auto prefix_of = [](const std::string& a, const std::string& b) {
      return b.size() > a.size() && b.compare(0, a.size(), a) == 0 && b[a.size()] == '.';
    };
    if (prefix_of(f.key, field.key) || prefix_of(field.key, f.key)) {
      registration_error_ = "config: key '" + field.key + "' conflicts with '" + f.key + "'";
      return;
    }
  }
  fields_.push_back(std::move(field));
}

void ConfigBinder::add_integer(const std::string& key, int64_t min, int64_t max,
                               std::function<void(int64_t)> set, std::function<int64_t()> get) {
  Field f;
  f.key = key;
  f.type = Type::kInteger;
  f.int_min = min;
  f.int_max = max;
  f.set_int = std::move(set);
  f.get_int = std::move(get);
  add_field(std::move(f));
}

void ConfigBinder::add(const std::string& key, double* field, double min, double max) {
  Field f;
  f.key = key;
  f.type = Type::kFloat;
  f.float_min = min;
  f.float_max = max;
  f.set_float = [field](double v) { *field = v; };
  f.get_float = [field] { return *field; };
  add_field(std::move(f));
}

void ConfigBinder::add(const std::string& key, float* field, float min, float max) {
  Field f;
  f.key = key;
  f.type = Type::kFloat;
  f.float_min = static_cast<double>(min);
  f.float_max = static_cast<double>(max);
  f.set_float = [field](double v) { *field = static_cast<float>(v); };
  f.get_float = [field] { return static_cast<double>(*field); };
  add_field(std::move(f));
}

void ConfigBinder::add_bool(const std::string& key, bool* field) {
  Field f;
  f.key = key;
  f.type = Type::kBool;
  f.bool_field = field;
  add_field(std::move(f));
}

void ConfigBinder::add_string(const std::string& key, std::string* field,
                              std::vector<std::string> allowed) {
  Field f;
  f.key = key;
  f.type = Type::kString;
  f.string_field = field;
  f.allowed = std::move(allowed);
  add_field(std::move(f));
}

const ConfigBinder::Field* ConfigBinder::find(const std::string& key) const {
  for (const Field& f : fields_) {
    if (f.key == key) return &f;
  }
  return nullptr;
}

std::vector<std::string> ConfigBinder::keys() const {
  std::vector<std::string> out;
  for (const Field& f : fields_) out.push_back(f.key);
  return out;
}

Status ConfigBinder::load_file(const std::string& path) {
  Expected<std::string> text = read_file_bytes(path);
  if (!text) return text.error();
  return load_string(*text, path);
}

namespace {

using Value = std::variant<int64_t, double, bool, std::string>;

// The physical lines of the text (1-based access through line(n)).
class Lines {
 public:
  explicit Lines(const std::string& text) {
    std::istringstream in(text);
    std::string raw;
    while (std::getline(in, raw)) lines_.push_back(raw);
  }
  std::string line(std::size_t n) const { return n >= 1 && n <= lines_.size() ? lines_[n - 1] : std::string(); }
  // The source text of a value: columns [begin, end) of one line (toml++'s 1-based columns).
  std::string token(const toml::source_region& r) const {
    const std::string l = line(r.begin.line);
    if (r.begin.line != r.end.line || r.begin.column < 1 || r.end.column <= r.begin.column) return trim(l.substr(std::min(l.size(), static_cast<std::size_t>(r.begin.column > 0 ? r.begin.column - 1 : 0))));
    return l.substr(std::min(l.size(), static_cast<std::size_t>(r.begin.column - 1)), r.end.column - r.begin.column);
  }
  std::size_t size() const { return lines_.size(); }

 private:
  std::vector<std::string> lines_;
};

// A header line "[name]" (not "[[name]]"): its trimmed name, else empty.
std::string header_name(const std::string& line) {
  const std::string t = trim(line);
  if (t.size() < 2 || t[0] != '[' || t[1] == '[') return {};
  const std::size_t close = t.find(']');
  return close == std::string::npos ? std::string() : trim(t.substr(1, close - 1));
}

bool decimal_token(const std::string& t) {
  std::size_t i = (!t.empty() && (t[0] == '+' || t[0] == '-')) ? 1 : 0;
  if (i >= t.size()) return false;
  for (; i < t.size(); ++i) {
    if (t[i] < '0' || t[i] > '9') return false;
  }
  return true;
}

// A float literal as the config has always taken it: digits, '.', exponent, or inf/nan
// (no hex, no underscores).
bool float_token(const std::string& t) {
  const std::string body = (!t.empty() && (t[0] == '+' || t[0] == '-')) ? t.substr(1) : t;
  if (body == "inf" || body == "nan") return true;
  bool digit = false;
  for (char c : body) {
    if (c >= '0' && c <= '9') digit = true;
    else if (c != '.' && c != 'e' && c != 'E' && c != '+' && c != '-') return false;
  }
  return digit;
}

}  // namespace

std::string ConfigBinder::diagnose(const std::string& name, const std::string& text, std::size_t line_no,
                                   const std::string& description) const {
  // toml++ found the error; this names it in the config's own terms where it can (the
  // key, the value as written, the type the field wants).
  const Lines lines(text);
  const std::string where = name + ":" + std::to_string(line_no) + ": ";
  const std::string line = trim(lines.line(line_no));
  std::string section;
  std::map<std::string, std::size_t> keys_before, sections_before;
  for (std::size_t n = 1; n < line_no; ++n) {
    const std::string l = trim(lines.line(n));
    if (!header_name(l).empty()) {
      section = header_name(l);
      sections_before.emplace(section, n);
    } else if (const std::size_t eq = l.find('='); eq != std::string::npos && !l.empty() && l[0] != '#') {
      const std::string k = trim(l.substr(0, eq));
      keys_before.emplace(section.empty() ? k : section + "." + k, n);
    }
  }
  const std::string fallback = where + description;
  if (!line.empty() && line[0] == '[') {
    const std::string header = header_name(line);
    if (const auto seen = sections_before.find(header); !header.empty() && seen != sections_before.end()) {
      return where + "section [" + header + "] defined twice (first on line " + std::to_string(seen->second) + ")";
    }
    if (line.size() > 1 && line[1] == '[') return where + "arrays of tables ([[...]]) are not supported";
    return fallback;
  }
  const std::size_t eq = line.find('=');
  if (eq == std::string::npos) {
    return where + "malformed line, expected `key = value` or `[section]`: " + line;
  }
  const std::string key = trim(line.substr(0, eq));
  if (!valid_dotted_name(key)) return where + "invalid key '" + printable(key) + "' (bare keys of A-Z a-z 0-9 _ - and dots)";
  const std::string full = section.empty() ? key : section + "." + key;
  if (const auto seen = keys_before.find(full); seen != keys_before.end()) {
    return where + "duplicate key '" + full + "' (first set on line " + std::to_string(seen->second) + ")";
  }
  const Field* field = find(full);
  if (field == nullptr) return unknown_key_message(where, full);
  std::string value = trim(line.substr(eq + 1));
  if (value.empty() || value[0] == '#') return where + full + ": missing value";
  if (value[0] == '"' || value[0] == '\'') {
    return where + full + ": " + description;
  }
  value = trim(value.substr(0, value.find('#')));
  if (value.find_first_of(" \t") != std::string::npos) return where + full + ": malformed value '" + printable(value) + "' (one value a line)";
  switch (field->type) {
    case Type::kInteger:
      return where + full + ": expected an integer, got '" + printable(value) + "'" + (decimal_token(value) && value.size() > 18 ? " (too large)" : "");
    case Type::kFloat: return where + full + ": expected a number, got '" + printable(value) + "'";
    case Type::kBool: return where + full + ": expected true or false, got '" + printable(value) + "'";
    case Type::kString: return where + full + ": expected a quoted string, got '" + printable(value) + "'";
  }
  return fallback;
}

std::string ConfigBinder::unknown_key_message(const std::string& where, const std::string& full) const {
  std::string message = where + "unknown key '" + printable(full) + "'";
  std::size_t best = 4;
  std::string suggestion;
  for (const Field& f : fields_) {
    const std::size_t d = edit_distance(full, f.key);
    if (d < best) {
      best = d;
      suggestion = f.key;
    }
  }
  if (!suggestion.empty()) message += " (did you mean '" + suggestion + "'?)";
  return message;
}

Status ConfigBinder::load_string(const std::string& text, const std::string& name) {
  if (!registration_error_.empty()) return make_error(registration_error_);
  if (text.find('\0') != std::string::npos) {
    const std::size_t line = 1 + static_cast<std::size_t>(std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(text.find('\0')), '\n'));
    return make_error(name + ":" + std::to_string(line) + ": NUL byte in line");
  }
  // ASCII only: toml++ 3.3.0 (Debian 12) reaches __builtin_unreachable() on some non-ASCII
  // code points where it looks for whitespace (marzer/tomlplusplus#190, #295; found here by
  // fuzz_config), and every key and value adit reads is ASCII anyway.
  for (std::size_t i = 0; i < text.size(); ++i) {
    const auto byte = static_cast<unsigned char>(text[i]);
    if (byte >= 0x80) {
      const std::size_t line = 1 + static_cast<std::size_t>(
                                       std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(i), '\n'));
      char hex[8];
      std::snprintf(hex, sizeof hex, "0x%02x", byte);
      return make_error(name + ":" + std::to_string(line) + ": non-ASCII byte " + hex +
                        " (the config file is ASCII text)");
    }
  }
  toml::parse_result parsed = toml::parse(std::string_view(text), std::string_view(name));
  if (!parsed) {
    const toml::parse_error& e = parsed.error();
    return make_error(diagnose(name, text, e.source().begin.line, printable(e.description(), 200)));
  }
  const Lines lines(text);
  // Every error is collected with its line; the first in the file is reported.
  std::vector<std::pair<std::size_t, std::string>> errors;
  std::vector<std::pair<const Field*, Value>> pending;
  const auto error_at = [&](std::size_t line, const std::string& what) {
    errors.emplace_back(line, name + ":" + std::to_string(line) + ": " + what);
  };
  const auto is_prefix = [this](const std::string& full) {
    for (const Field& f : fields_) {
      if (f.key.compare(0, full.size() + 1, full + ".") == 0) return true;
    }
    return false;
  };
  const std::function<void(const toml::table&, const std::string&)> walk = [&](const toml::table& table,
                                                                              const std::string& prefix) {
    for (const auto& [k, node] : table) {
      const std::string full = prefix.empty() ? std::string(k.str()) : prefix + "." + std::string(k.str());
      const std::size_t line = k.source().begin.line;
      const std::string where = name + ":" + std::to_string(line) + ": ";
      const Field* field = find(full);
      if (const toml::table* sub = node.as_table()) {
        if (field == nullptr && !is_prefix(full)) {
          const std::size_t header_line = sub->source().begin.line;
          if (header_name(lines.line(header_line)) == full) {
            error_at(header_line, "unknown section [" + full + "]");
          } else {
            errors.emplace_back(line, unknown_key_message(where, full));
          }
          continue;
        }
        if (field != nullptr) {
          error_at(line, full + ": expected a value, got a table");
          continue;
        }
        walk(*sub, full);
        continue;
      }
      if (const toml::array* arr = node.as_array(); arr != nullptr && arr->is_array_of_tables() && !arr->empty()) {
        error_at(line, "arrays of tables ([[...]]) are not supported");
        continue;
      }
      if (field == nullptr) {
        errors.emplace_back(line, unknown_key_message(where, full));
        continue;
      }
      const std::string token = lines.token(node.source());
      switch (field->type) {
        case Type::kInteger: {
          const auto* v = node.as_integer();
          if (v == nullptr || !decimal_token(token)) {
            error_at(line, full + ": expected an integer, got '" + printable(token) + "'");
          } else if (v->get() < field->int_min || v->get() > field->int_max) {
            error_at(line, full + " = " + printable(token) + ": out of range " + std::to_string(field->int_min) + ".." +
                               std::to_string(field->int_max));
          } else {
            pending.emplace_back(field, Value(v->get()));
          }
          break;
        }
        case Type::kFloat: {
          double v = 0.0;
          bool ok = float_token(token);
          if (const auto* i = node.as_integer()) v = static_cast<double>(i->get());
          else if (const auto* d = node.as_floating_point()) v = d->get();
          else ok = false;
          if (!ok) {
            error_at(line, full + ": expected a number, got '" + printable(token) + "'");
          } else if (std::isnan(v) || v < field->float_min || v > field->float_max) {
            error_at(line, full + " = " + printable(token) + ": out of range " + format_float(field->float_min) + ".." +
                               format_float(field->float_max));
          } else {
            pending.emplace_back(field, Value(v));
          }
          break;
        }
        case Type::kBool:
          if (const auto* b = node.as_boolean()) pending.emplace_back(field, Value(b->get()));
          else error_at(line, full + ": expected true or false, got '" + printable(token) + "'");
          break;
        case Type::kString: {
          const auto* str = node.as_string();
          if (str == nullptr) {
            error_at(line, full + ": expected a quoted string, got '" + printable(token) + "'");
            break;
          }
          if (!field->allowed.empty()) {
            bool ok = false;
            std::string list;
            for (const std::string& a : field->allowed) {
              ok = ok || a == str->get();
              list += (list.empty() ? "" : ", ") + quote(a);
            }
            if (!ok) {
              error_at(line, full + " = " + printable(token) + ": not one of " + list);
              break;
            }
          }
          pending.emplace_back(field, Value(str->get()));
          break;
        }
      }
    }
  };
  walk(parsed.table(), "");
  if (!errors.empty()) {
    std::stable_sort(errors.begin(), errors.end(),
                     [](const auto& a, const auto& b) { return a.first < b.first; });
    return make_error(errors.front().second);
  }
  // Everything parsed and validated: apply.
  for (auto& [field, value] : pending) {
    switch (field->type) {
      case Type::kInteger: field->set_int(std::get<int64_t>(value)); break;
      case Type::kFloat: field->set_float(std::get<double>(value)); break;
      case Type::kBool: *field->bool_field = std::get<bool>(value); break;
      case Type::kString: *field->string_field = std::get<std::string>(value); break;
    }
  }
  return {};
}

std::string ConfigBinder::dump() const {
  std::vector<std::string> sections;
  for (const Field& f : fields_) {
    const std::string s = section_of(f.key);
    bool seen = false;
    for (const std::string& t : sections) seen = seen || t == s;
    if (!seen) sections.push_back(s);
  }
  // Top-level keys must precede every header, so the unsectioned group goes first.
  std::stable_partition(sections.begin(), sections.end(),
                        [](const std::string& s) { return s.empty(); });
  std::string out;
  for (const std::string& s : sections) {
    if (!s.empty()) out += (out.empty() ? "[" : "\n[") + s + "]\n";
    for (const Field& f : fields_) {
      if (section_of(f.key) != s) continue;
      const std::string key = s.empty() ? f.key : f.key.substr(s.size() + 1);
      std::string value, comment;
      switch (f.type) {
        case Type::kInteger:
          value = std::to_string(f.get_int());
          comment = std::to_string(f.int_min) + ".." + std::to_string(f.int_max);
          break;
        case Type::kFloat:
          value = format_float(f.get_float());
          comment = format_float(f.float_min) + ".." + format_float(f.float_max);
          break;
        case Type::kBool:
          value = *f.bool_field ? "true" : "false";
          comment = "true or false";
          break;
        case Type::kString:
          value = quote(*f.string_field);
          for (const std::string& a : f.allowed) comment += (comment.empty() ? "" : ", ") + quote(a);
          if (comment.empty()) comment = "string";
          break;
      }
      out += key + " = " + value + "  # " + comment + "\n";
    }
  }
  return out;
}

}  // namespace adit
