#pragma once
// read_file_bytes: a whole file into memory, for every loader (binary formats and text
// alike). The size is checked against the input limit (platform/read_limits.h) before a
// byte is read: from fstat for a regular file, while reading for a pipe. Start-up only
// (allocates). Errors name the path and the reason (errno's text, or the limit).
#include <string>

#include "memory/expected.h"

namespace adit {

Expected<std::string> read_file_bytes(const std::string& path);

}  // namespace adit
