#pragma once
// The subcommands of the `adit` program. Each returns the process exit code:
// 0 success, 1 the job ran but failed its own check, 2 bad input or usage.
namespace adit::cli {

int run_main(int argc, char** argv);         // adit run
int esdt_main(int argc, char** argv);        // adit esdt IN OUT
int plan_bench_main(int argc, char** argv);  // adit plan-bench MAP SCEN
int endpoint_main(int argc, char** argv);    // adit endpoint SCANS
int monitor_main(int argc, char** argv);     // adit monitor
int profile_main(int argc, char** argv);     // adit profile
int soak_main(int argc, char** argv);        // adit soak
int table_main(int argc, char** argv);       // adit table
int replay_main(int argc, char** argv);      // adit replay LOG
int vehicle_main(int argc, char** argv);     // adit vehicle (the simulator on DDS)
int keys_main(int argc, char** argv);        // adit keys init|add (DDS Security keystore)

// Part of the line `adit monitor` writes to stderr when it goes over from a silent shared
// memory to UDP; `adit soak` looks for it in each subscriber's log.
constexpr const char kMonitorShmSilent[] = "nothing came over shared memory";

}  // namespace adit::cli
