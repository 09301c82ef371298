#include "tools/adit/json_value.h"

#include <cmath>
#include <cstdint>

#include "platform/file_bytes.h"
#include "platform/json_io.h"

namespace adit::cli {
namespace {

JsonValue from_json(const Json& j) {
  JsonValue v;
  switch (j.type()) {
    case Json::value_t::null:
    case Json::value_t::discarded:
    case Json::value_t::binary: v.kind = JsonValue::Kind::kNull; break;
    case Json::value_t::boolean:
      v.kind = JsonValue::Kind::kBool;
      v.boolean = j.get<bool>();
      break;
    case Json::value_t::number_integer:
    case Json::value_t::number_unsigned:
    case Json::value_t::number_float:
      v.kind = JsonValue::Kind::kNumber;
      v.number = j.get<double>();
      break;
    case Json::value_t::string:
      v.kind = JsonValue::Kind::kString;
      v.text = j.get<std::string>();
      break;
    case Json::value_t::array:
      v.kind = JsonValue::Kind::kArray;
      for (const Json& item : j) v.items.push_back(from_json(item));
      break;
    case Json::value_t::object:
      v.kind = JsonValue::Kind::kObject;
      for (auto it = j.begin(); it != j.end(); ++it) v.members.emplace(it.key(), from_json(it.value()));
      break;
  }
  return v;
}

Json to_json_doc(const JsonValue& v) {
  switch (v.kind) {
    case JsonValue::Kind::kNull: return nullptr;
    case JsonValue::Kind::kBool: return v.boolean;
    case JsonValue::Kind::kNumber:
      // Whole numbers (counts, frames) are written back as integers, as adit wrote them.
      if (std::isfinite(v.number) && std::fabs(v.number) < 9.0e15 && v.number == std::trunc(v.number)) {
        return static_cast<int64_t>(v.number);
      }
      return v.number;
    case JsonValue::Kind::kString: return v.text;
    case JsonValue::Kind::kArray: {
      Json out = Json::array();
      for (const JsonValue& item : v.items) out.push_back(to_json_doc(item));
      return out;
    }
    case JsonValue::Kind::kObject: {
      Json out = Json::object();
      for (const auto& [key, member] : v.members) out[key] = to_json_doc(member);
      return out;
    }
  }
  return nullptr;
}

}  // namespace

const JsonValue* JsonValue::find(const std::string& dotted_path) const {
  const JsonValue* v = this;
  std::size_t start = 0;
  while (start <= dotted_path.size()) {
    const std::size_t dot = dotted_path.find('.', start);
    const std::string key = dotted_path.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
    if (v->kind != Kind::kObject) return nullptr;
    const auto it = v->members.find(key);
    if (it == v->members.end()) return nullptr;
    v = &it->second;
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  return v;
}

double JsonValue::number_at(const std::string& dotted_path, double fallback) const {
  const JsonValue* v = find(dotted_path);
  return v != nullptr && v->kind == Kind::kNumber ? v->number : fallback;
}

Expected<JsonValue> parse_json(const std::string& text) {
  Expected<Json> j = parse_json_strict(text, "<text>");
  if (!j) return j.error();
  return from_json(*j);
}

std::string to_json_text(const JsonValue& v) { return json_text(to_json_doc(v)); }

Json as_json(const JsonValue& v) { return to_json_doc(v); }

Expected<JsonValue> read_json_file(const std::string& path) {
  Expected<std::string> text = read_file_bytes(path);
  if (!text) return text.error();
  Expected<Json> j = parse_json_strict(*text, path);
  if (!j) return j.error();
  return from_json(*j);
}

}  // namespace adit::cli
