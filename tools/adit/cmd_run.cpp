// Placeholder until the command is implemented.
#include <cstdio>

#include "tools/adit/commands.h"

namespace adit::cli {
int run_main(int /*argc*/, char** /*argv*/) {
  std::fprintf(stderr, "adit: this command is not built yet\n");
  return 2;
}
}  // namespace adit::cli
