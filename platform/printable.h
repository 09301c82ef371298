#pragma once
// printable: text from an input file made safe for a one-line error message. Bytes outside
// printable ASCII become \xHH, and long text is cut ("..."), so a garbage or binary file
// never echoes raw bytes (or a megabyte line) to the terminal. Thread-safety: reentrant.
#include <cstddef>
#include <string>
#include <string_view>

namespace adit {

std::string printable(std::string_view text, std::size_t max_chars = 60);

}  // namespace adit
