#pragma once
// ArgReader: walks a command's arguments and parses option values with range checks,
// producing one-line errors that name the command, the option and the value.
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "memory/expected.h"

namespace adit::cli {

class ArgReader {
 public:
  ArgReader(std::string command, int argc, char** argv)
      : command_(std::move(command)), argc_(argc), argv_(argv) {}

  // Advances to the next argument; false at the end. argv[0] (the command) is skipped.
  bool next() { return ++index_ < argc_; }
  bool is(const char* option) const { return current() == option; }
  // The argument at hand; after a *_value() call, that value's text.
  std::string current() const { return index_ < argc_ ? argv_[index_] : ""; }

  Expected<std::string> string_value() {
    const std::string option = current();
    if (index_ + 1 >= argc_) return make_error(command_ + ": " + option + " needs a value");
    return std::string(argv_[++index_]);
  }
  // A value in [min, max].
  Expected<double> double_value(double min, double max) { return bounded_double(min, false, max); }
  // A value in (0, max]: lengths and durations that must be strictly positive, whose
  // smallest sensible value is not worth naming (e.g. a voxel edge in metres).
  Expected<double> positive_double_value(double max) { return bounded_double(0.0, true, max); }
  Expected<uint64_t> uint_value(uint64_t min, uint64_t max) {
    const std::string option = current();
    auto text = string_value();
    if (!text) return text.error();
    errno = 0;
    char* end = nullptr;
    const unsigned long long v = std::strtoull(text->c_str(), &end, 10);
    if (text->empty() || (*text)[0] == '-' || *end != '\0' || errno != 0) {
      return make_error(command_ + ": " + option + " '" + *text + "' is not a non-negative integer");
    }
    if (v < min || v > max) {
      return make_error(command_ + ": " + option + " " + *text + " is out of range [" +
                        std::to_string(min) + ", " + std::to_string(max) + "]");
    }
    return static_cast<uint64_t>(v);
  }
  Error unknown() const {
    return make_error(command_ + ": unknown option '" + current() + "' (try --help)");
  }

 private:
  Expected<double> bounded_double(double min, bool min_exclusive, double max) {
    const std::string option = current();
    auto text = string_value();
    if (!text) return text.error();
    errno = 0;
    char* end = nullptr;
    const double v = std::strtod(text->c_str(), &end);
    if (text->empty() || *end != '\0' || errno != 0 || !std::isfinite(v)) {
      return make_error(command_ + ": " + option + " '" + *text + "' is not a number");
    }
    if (v < min || (min_exclusive && v == min) || v > max) {
      return make_error(command_ + ": " + option + " " + *text + " is out of range " +
                        (min_exclusive ? "(" : "[") + trim(min) + ", " + trim(max) + "]");
    }
    return v;
  }
  static std::string trim(double v) {
    std::string s = std::to_string(v);
    while (!s.empty() && s.back() == '0') s.pop_back();
    if (!s.empty() && s.back() == '.') s.pop_back();
    return s;
  }
  std::string command_;
  int argc_;
  char** argv_;
  int index_ = 0;
};

}  // namespace adit::cli
