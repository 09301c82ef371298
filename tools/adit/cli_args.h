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
  std::string current() const { return index_ < argc_ ? argv_[index_] : ""; }

  Expected<std::string> string_value() {
    const std::string option = current();
    if (index_ + 1 >= argc_) return make_error(command_ + ": " + option + " needs a value");
    return std::string(argv_[++index_]);
  }
  Expected<double> double_value(double min, double max) {
    const std::string option = current();
    auto text = string_value();
    if (!text) return text.error();
    errno = 0;
    char* end = nullptr;
    const double v = std::strtod(text->c_str(), &end);
    if (text->empty() || *end != '\0' || errno != 0 || !std::isfinite(v)) {
      return make_error(command_ + ": " + option + " '" + *text + "' is not a number");
    }
    if (v < min || v > max) {
      return make_error(command_ + ": " + option + " " + *text + " is out of range [" +
                        trim(min) + ", " + trim(max) + "]");
    }
    return v;
  }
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
