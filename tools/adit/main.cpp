// adit: the real-time local planner of Jung et al., "Robust Collision-free Lightweight
// Aerial Autonomy for Unknown Area Exploration". See README.md for the commands.
#include <signal.h>

#include <cstdio>
#include <cstring>

#include "platform/atomic_file.h"
#include "tools/adit/commands.h"

namespace {

void print_usage(std::FILE* out) {
  std::fputs(
      "usage: adit <command> [options]\n"
      "\n"
      "commands:\n"
      "  run          fly the built-in mine world through the planner (the main job)\n"
      "  esdt         signed Euclidean distance transform of a map: adit esdt IN OUT\n"
      "  plan-bench   A* on a Moving AI benchmark: adit plan-bench MAP SCEN\n"
      "  endpoint     end-point selection on a scan file: adit endpoint SCANS\n"
      "  monitor      live view of the deadline telemetry over DDS\n"
      "  profile      latency profiling run: report directory with JSON and plots\n"
      "  soak         long run with load and injected faults; exit 0 if nothing was lost\n"
      "  table        the paper's exploration table from fast-mode runs (seeds x worlds)\n"
      "  replay       end-points and mapping on a CARMEN laser log: adit replay LOG\n"
      "  vehicle      the simulator as a vehicle on DDS, for a planner in another process\n"
      "  keys         DDS Security keystore: adit keys init DIR | add DIR NAME\n"
      "\n"
      "adit <command> --help shows the options and exit codes of a command. Everywhere:\n"
      "0 done, 2 bad options or input (one line on stderr naming the file, line or field);\n"
      "1 a run that completed but failed its own check.\n",
      out);
}

struct Command {
  const char* name;
  int (*main)(int, char**);
};

constexpr Command kCommands[] = {
    {"run", adit::cli::run_main},
    {"esdt", adit::cli::esdt_main},
    {"plan-bench", adit::cli::plan_bench_main},
    {"endpoint", adit::cli::endpoint_main},
    {"monitor", adit::cli::monitor_main},
    {"profile", adit::cli::profile_main},
    {"soak", adit::cli::soak_main},
    {"table", adit::cli::table_main},
    {"replay", adit::cli::replay_main},
    {"vehicle", adit::cli::vehicle_main},
    {"keys", adit::cli::keys_main},
};

}  // namespace

int main(int argc, char** argv) {
  // A file-size limit (ulimit -f) makes a write fail with EFBIG, which every writer checks
  // and reports, instead of killing adit half-way through a file.
  signal(SIGXFSZ, SIG_IGN);
  // Killed by a signal mid-write, no temporary of an output is left (atomic_file.h).
  adit::remove_temporaries_on_signal();
  if (argc < 2) {
    print_usage(stderr);
    return 2;
  }
  if (std::strcmp(argv[1], "--help") == 0 || std::strcmp(argv[1], "-h") == 0 ||
      std::strcmp(argv[1], "help") == 0) {
    print_usage(stdout);
    return 0;
  }
  for (const Command& command : kCommands) {
    if (std::strcmp(argv[1], command.name) == 0) return command.main(argc - 1, argv + 1);
  }
  std::fprintf(stderr, "adit: unknown command '%s'\n", argv[1]);
  print_usage(stderr);
  return 2;
}
