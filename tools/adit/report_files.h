#pragma once
// What the report-writing commands (adit profile, adit soak) share: the report directory,
// and the two JSON scalars they write by hand (numbers and strings).
#include <string>

#include "memory/expected.h"

namespace adit::cli {

// UTC now as 20261215T003816Z (for default report directory names).
std::string utc_stamp();

// The report directory: out_dir, or reports/<kind>-<utc_stamp()> when out_dir is empty;
// created with its parents. The error names the directory.
Expected<std::string> make_report_dir(const std::string& out_dir, const char* kind);

// A JSON number with 6 significant digits; null for NaN and infinities (JSON has none).
std::string json_number(double v);

// A JSON string: quotes and backslashes escaped, control characters dropped.
std::string json_quoted(const std::string& s);

}  // namespace adit::cli
