// Placeholder until adit soak lands.
#include <cstdio>

#include "tools/adit/commands.h"

namespace adit::cli {
int soak_main(int /*argc*/, char** /*argv*/) {
  std::fprintf(stderr, "adit soak: this command is not built yet\n");
  return 2;
}
}  // namespace adit::cli
