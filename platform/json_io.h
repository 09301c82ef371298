#pragma once
// JSON for every file adit writes or reads, through nlohmann-json (README, "Libraries and
// why"). `Json` keeps keys in insertion order, so written files read in a fixed order.
// Writing never throws: strings that are not UTF-8 are written with U+FFFD in their place,
// NaN and infinities as null. Reading rejects what a hand-written JSON file could get
// wrong without anyone noticing: duplicate keys (naming the key), trailing text.
// Tool and start-up use only (allocates). Thread-safety: reentrant.
#include <string>

#include <nlohmann/json.hpp>

#include "memory/expected.h"

namespace adit {

using Json = nlohmann::ordered_json;

// One JSON document; errors start with `name` ("FILE: json: ...").
Expected<Json> parse_json_strict(const std::string& text, const std::string& name);

// The text of `j`: compact with indent < 0, else pretty-printed with that indent.
std::string json_text(const Json& j, int indent = -1);

// `into`'s keys plus those of the object `fields` that `into` lacks; a key present in both
// with a different value is an error naming it (a document never gets a key twice).
Status merge_json_fields(Json& into, const Json& fields);

}  // namespace adit
