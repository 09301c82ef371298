#include "platform/json_io.h"

#include <set>
#include <vector>

namespace adit {
namespace {

struct DuplicateKey {
  std::string key;
};

}  // namespace

Expected<Json> parse_json_strict(const std::string& text, const std::string& name) {
  // The parser's callback sees every key in document order: one set of keys per open
  // object. nlohmann itself keeps the last of two equal keys without a word.
  std::vector<std::set<std::string>> open;
  const Json::parser_callback_t check = [&open](int /*depth*/, nlohmann::json::parse_event_t event,
                                                Json& parsed) {
    using Event = nlohmann::json::parse_event_t;
    if (event == Event::object_start) {
      open.emplace_back();
    } else if (event == Event::object_end) {
      if (!open.empty()) open.pop_back();
    } else if (event == Event::key && !open.empty()) {
      const std::string& key = parsed.get_ref<const std::string&>();
      if (!open.back().insert(key).second) throw DuplicateKey{key};
    }
    return true;
  };
  try {
    return Json::parse(text, check, /*allow_exceptions=*/true, /*ignore_comments=*/false);
  } catch (const DuplicateKey& d) {
    return make_error(name + ": json: duplicate key \"" + d.key + "\"");
  } catch (const Json::exception& e) {
    return make_error(name + ": json: " + e.what());
  }
}

std::string json_text(const Json& j, int indent) {
  return j.dump(indent, ' ', /*ensure_ascii=*/false, Json::error_handler_t::replace);
}

Status merge_json_fields(Json& into, const Json& fields) {
  if (!into.is_object() || !fields.is_object()) return make_error("json: merging a non-object");
  for (auto it = fields.begin(); it != fields.end(); ++it) {
    const auto found = into.find(it.key());
    if (found == into.end()) {
      into[it.key()] = it.value();
    } else if (*found != it.value()) {
      return make_error("json: key \"" + it.key() + "\" given twice with different values");
    }
  }
  return {};
}

}  // namespace adit
