#pragma once
// What the report-writing commands (adit profile, adit soak) share: the report directory,
// and the number format of the arguments they pass to their children.
#include <string>

#include "memory/expected.h"

namespace adit::cli {

// UTC now as 20261215T003816Z (for default report directory names).
std::string utc_stamp();

// The report directory: out_dir, or reports/<kind>-<utc_stamp()> when out_dir is empty;
// created with its parents. The error names the directory.
Expected<std::string> make_report_dir(const std::string& out_dir, const char* kind);

// A number with 6 significant digits (for command lines and messages; JSON files are
// written by nlohmann-json, platform/json_io.h); "null" for NaN and infinities.
std::string json_number(double v);

}  // namespace adit::cli
