// libFuzzer target: ConfigBinder::load_string (adit's config file: TOML through toml++), with
// a representative set of fields: signed/unsigned/narrow integers, double and float with
// finite and infinite bounds, bools, free and enumerated strings, nested sections.
// Properties beyond "no crash": a failed load changes no field, and after a successful
// load dump() is accepted by a fresh binder and reproduces itself (the round trip).
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>

#include "platform/config_file.h"

namespace {

struct Fields {
  int top = 0;
  int occupied_above = 70;
  bool unknown_is_occupied = false;
  uint32_t samples = 64;
  double horizon_m = 5.0;
  double lpf_time_constant_s = 0.1;
  double resolution_m = 0.05;
  float noise_m = 0.01F;
  int64_t seed = 7;
  uint8_t small = 3;
  int16_t offset = -2;
  std::string world = "subt";
  std::string label = "default label";
  bool fast = true;
};

void bind(adit::ConfigBinder& b, Fields& f) {
  b.add("top", &f.top, -5, 5);
  b.add("threshold.occupied_above", &f.occupied_above, 0, 100);
  b.add_bool("threshold.unknown_is_occupied", &f.unknown_is_occupied);
  b.add("endpoint.samples", &f.samples, uint32_t{1}, uint32_t{4096});
  b.add("endpoint.horizon_m", &f.horizon_m, 1.0, 20.0);
  b.add("endpoint.lpf_time_constant_s", &f.lpf_time_constant_s, 0.0, HUGE_VAL);
  b.add("esdt.resolution_m", &f.resolution_m, 0.01, 1.0);
  b.add("sim.noise_m", &f.noise_m, 0.0F, 1.0F);
  b.add("sim.seed", &f.seed, int64_t{-1000000000000}, int64_t{1000000000000});
  b.add("sim.small", &f.small, uint8_t{0}, uint8_t{200});
  b.add("sim.offset", &f.offset, int16_t{-1000}, int16_t{1000});
  b.add_string("sim.world", &f.world, {"subt", "office", "forest"});
  b.add_string("sim.deep.label", &f.label);
  b.add_bool("run.fast", &f.fast);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  Fields fields;
  adit::ConfigBinder binder;
  bind(binder, fields);
  const std::string before = binder.dump();
  const adit::Status loaded = binder.load_string(text, "fuzz.toml");
  if (!loaded) {
    if (binder.dump() != before) __builtin_trap();  // a failed load must change nothing
    return 0;
  }
  const std::string dumped = binder.dump();
  Fields again;
  adit::ConfigBinder reload;
  bind(reload, again);
  if (!reload.load_string(dumped, "dump.toml")) __builtin_trap();
  if (reload.dump() != dumped) __builtin_trap();
  return 0;
}
