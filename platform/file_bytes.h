#pragma once
// read_file_bytes: a whole file into memory, for the loaders that parse binary formats
// (.npy, PGM, PNG). Start-up only (allocates). Errors name the path and the reason.
#include <string>

#include "memory/expected.h"

namespace adit {

Expected<std::string> read_file_bytes(const std::string& path);

}  // namespace adit
