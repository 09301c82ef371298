#pragma once
// The --world values every command takes (run, table, profile, soak): a built-in world or a
// map file. Checked before anything runs, so a typo never costs a run.
#include <string>

#include "memory/expected.h"

namespace adit::cli {

// "small, subt, office, forest"
extern const char* const kBuiltInWorlds;

// Ok for a built-in name or a readable .yaml/.yml/.map file; otherwise an error naming the
// option, the value, the built-in worlds and (for a path) why the file cannot be used.
Status check_world(const std::string& world, const char* option = "--world");

}  // namespace adit::cli
