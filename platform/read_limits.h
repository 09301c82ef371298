#pragma once
// The limit every loader checks before it reads or allocates: a file's size (fstat) and the
// size a header declares (image pixels, grid voxels) are compared with it first, so an
// oversized or hostile input fails at once, in little memory, with a message naming the
// file, the limit and how to raise it. One knob for every loader: the environment variable
// ADIT_MAX_INPUT_MB (default 256, at most 65536), read once.
// Thread-safety: reentrant (the knob is read on first use, thread-safe static).
#include <cstdint>
#include <string>

#include "memory/expected.h"

namespace adit {

inline constexpr uint64_t kDefaultMaxInputMb = 256;
inline constexpr const char* kMaxInputEnv = "ADIT_MAX_INPUT_MB";

// The limit in bytes (ADIT_MAX_INPUT_MB, or the default when unset or malformed).
uint64_t max_input_bytes();

// Ok when `bytes` (of `what`: "file", "decoded image", "grid") is within the limit; the
// error reads "PATH: WHAT of N MB is over the 256 MB input limit (raise it with
// ADIT_MAX_INPUT_MB=...)".
Status check_input_size(const std::string& path, uint64_t bytes, const char* what);

}  // namespace adit
