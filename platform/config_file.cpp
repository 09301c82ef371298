#include "platform/config_file.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <utility>
#include <variant>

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

// Rest of a line after a value or header: only blanks or a comment may follow.
bool only_comment(const std::string& rest) {
  const std::string t = trim(rest);
  return t.empty() || t[0] == '#';
}

bool parse_integer(const std::string& token, int64_t* out, bool* overflow) {
  *overflow = false;
  std::size_t i = (token[0] == '+' || token[0] == '-') ? 1 : 0;
  if (i >= token.size()) return false;
  for (std::size_t j = i; j < token.size(); ++j) {
    if (token[j] < '0' || token[j] > '9') return false;
  }
  errno = 0;
  const long long v = std::strtoll(token.c_str(), nullptr, 10);
  if (errno == ERANGE) {
    *overflow = true;
    return false;
  }
  *out = static_cast<int64_t>(v);
  return true;
}

bool parse_float(const std::string& token, double* out) {
  const std::string body = (token[0] == '+' || token[0] == '-') ? token.substr(1) : token;
  const double sign = token[0] == '-' ? -1.0 : 1.0;
  if (body == "inf") {
    *out = sign * HUGE_VAL;
    return true;
  }
  if (body == "nan") {
    *out = std::nan("");
    return true;
  }
  bool digit = false;
  for (char c : body) {
    if (c >= '0' && c <= '9') {
      digit = true;
    } else if (c != '.' && c != 'e' && c != 'E' && c != '+' && c != '-') {
      return false;  // also keeps strtod's hex floats and "infinity" out
    }
  }
  if (!digit) return false;
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(token.c_str(), &end);
  if (end != token.c_str() + token.size()) return false;
  if (errno == ERANGE && std::isinf(v)) return false;
  *out = v;
  return true;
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
      default: out += c;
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
  std::ifstream in(path, std::ios::binary);
  if (!in) return make_error(path + ": cannot open config file");
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) return make_error(path + ": read error");
  return load_string(text.str(), path);
}

Status ConfigBinder::load_string(const std::string& text, const std::string& name) {
  if (!registration_error_.empty()) return make_error(registration_error_);
  using Value = std::variant<int64_t, double, bool, std::string>;
  std::vector<std::pair<const Field*, Value>> pending;
  std::map<std::string, int> key_lines;
  std::map<std::string, int> section_lines;
  std::string section;
  std::istringstream lines(text);
  std::string raw;
  int line_no = 0;
  while (std::getline(lines, raw)) {
    ++line_no;
    const std::string where = name + ":" + std::to_string(line_no) + ": ";
    if (raw.find('\0') != std::string::npos) return make_error(where + "NUL byte in line");
    const std::string line = trim(raw);
    if (line.empty() || line[0] == '#') continue;

    if (line[0] == '[') {
      if (line.size() > 1 && line[1] == '[') {
        return make_error(where + "arrays of tables ([[...]]) are not supported");
      }
      const std::size_t close = line.find(']');
      if (close == std::string::npos) return make_error(where + "section header without ']': " + line);
      const std::string header = trim(line.substr(1, close - 1));
      if (!only_comment(line.substr(close + 1))) {
        return make_error(where + "unexpected text after section header [" + header + "]");
      }
      if (!valid_dotted_name(header)) return make_error(where + "invalid section name '" + header + "'");
      bool known = false;
      for (const Field& f : fields_) {
        if (f.key.compare(0, header.size() + 1, header + ".") == 0) known = true;
      }
      if (!known) return make_error(where + "unknown section [" + header + "]");
      const auto seen = section_lines.find(header);
      if (seen != section_lines.end()) {
        return make_error(where + "section [" + header + "] defined twice (first on line " +
                          std::to_string(seen->second) + ")");
      }
      section_lines[header] = line_no;
      section = header;
      continue;
    }

    const std::size_t eq = line.find('=');
    if (eq == std::string::npos) {
      return make_error(where + "malformed line, expected `key = value` or `[section]`: " + line);
    }
    const std::string key = trim(line.substr(0, eq));
    if (!valid_dotted_name(key)) {
      return make_error(where + "invalid key '" + key + "' (bare keys of A-Z a-z 0-9 _ - and dots)");
    }
    const std::string full = section.empty() ? key : section + "." + key;
    const Field* field = find(full);
    if (field == nullptr) {
      std::string message = where + "unknown key '" + full + "'";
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
      return make_error(message);
    }
    const auto seen = key_lines.find(full);
    if (seen != key_lines.end()) {
      return make_error(where + "duplicate key '" + full + "' (first set on line " +
                        std::to_string(seen->second) + ")");
    }
    key_lines[full] = line_no;

    // The value: a quoted string, or a bare token up to a comment.
    const std::string rest = trim(line.substr(eq + 1));
    if (rest.empty()) return make_error(where + full + ": missing value");
    std::string token;
    bool quoted = false;
    std::string unquoted;
    if (rest[0] == '"') {
      quoted = true;
      std::size_t i = 1;
      bool closed = false;
      for (; i < rest.size(); ++i) {
        const char c = rest[i];
        if (c == '"') {
          closed = true;
          break;
        }
        if (c == '\\') {
          if (i + 1 >= rest.size()) break;
          const char e = rest[++i];
          switch (e) {
            case '"': unquoted += '"'; break;
            case '\\': unquoted += '\\'; break;
            case 'n': unquoted += '\n'; break;
            case 't': unquoted += '\t'; break;
            case 'r': unquoted += '\r'; break;
            default:
              return make_error(where + full + ": unsupported escape '\\" + std::string(1, e) +
                                "' in string");
          }
        } else {
          unquoted += c;
        }
      }
      if (!closed) return make_error(where + full + ": unterminated string: " + rest);
      token = rest.substr(0, i + 1);
      if (!only_comment(rest.substr(i + 1))) {
        return make_error(where + full + ": unexpected text after the string: " + rest);
      }
    } else {
      const std::size_t hash = rest.find('#');
      token = trim(hash == std::string::npos ? rest : rest.substr(0, hash));
      if (token.empty()) return make_error(where + full + ": missing value");
      if (token.find_first_of(" \t") != std::string::npos) {
        return make_error(where + full + ": malformed value '" + token + "' (one value a line)");
      }
    }

    switch (field->type) {
      case Type::kInteger: {
        int64_t v = 0;
        bool overflow = false;
        if (quoted || !parse_integer(token, &v, &overflow)) {
          return make_error(where + full + ": expected an integer, got '" + token + "'" +
                            (overflow ? " (too large)" : ""));
        }
        if (v < field->int_min || v > field->int_max) {
          return make_error(where + full + " = " + token + ": out of range " +
                            std::to_string(field->int_min) + ".." + std::to_string(field->int_max));
        }
        pending.emplace_back(field, Value(v));
        break;
      }
      case Type::kFloat: {
        double v = 0.0;
        if (quoted || !parse_float(token, &v)) {
          return make_error(where + full + ": expected a number, got '" + token + "'");
        }
        if (std::isnan(v) || v < field->float_min || v > field->float_max) {
          return make_error(where + full + " = " + token + ": out of range " +
                            format_float(field->float_min) + ".." + format_float(field->float_max));
        }
        pending.emplace_back(field, Value(v));
        break;
      }
      case Type::kBool:
        if (quoted || (token != "true" && token != "false")) {
          return make_error(where + full + ": expected true or false, got '" + token + "'");
        }
        pending.emplace_back(field, Value(token == "true"));
        break;
      case Type::kString: {
        if (!quoted) {
          return make_error(where + full + ": expected a quoted string, got '" + token + "'");
        }
        if (!field->allowed.empty()) {
          bool ok = false;
          std::string list;
          for (const std::string& a : field->allowed) {
            ok = ok || a == unquoted;
            list += (list.empty() ? "" : ", ") + quote(a);
          }
          if (!ok) {
            return make_error(where + full + " = " + token + ": not one of " + list);
          }
        }
        pending.emplace_back(field, Value(unquoted));
        break;
      }
    }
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
