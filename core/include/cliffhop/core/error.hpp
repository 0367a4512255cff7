#pragma once
/// \file error.hpp
/// Errors that a user's input can cause. They carry where the bad value came from (file,
/// line, key) so that a message can name it; the `cliffhop` command maps them to exit code 2.
/// Internal invariants are assertions, and expected outcomes (an infeasible hop, no route) are
/// status values, never these.

#include <stdexcept>
#include <string>
#include <utility>

namespace cliffhop {

/// Bad input from a user: a wrong type, a value out of its physical range, an unknown key,
/// a missing or unreadable file.
class InputError : public std::runtime_error {
 public:
  /// \param what  what is wrong, naming the value (e.g. "must be > 0, got -3")
  /// \param key   dotted key path of the offending field (e.g. "robot.mass_kg"), may be empty
  /// \param file  file the value came from, may be empty
  /// \param line  1-based line in \p file, 0 when unknown
  explicit InputError(std::string what, std::string key = {}, std::string file = {}, int line = 0)
      : std::runtime_error(format(what, key, file, line)),
        detail_(std::move(what)),
        key_(std::move(key)),
        file_(std::move(file)),
        line_(line) {}

  /// The message without its location.
  [[nodiscard]] const std::string& detail() const noexcept { return detail_; }
  [[nodiscard]] const std::string& key() const noexcept { return key_; }
  [[nodiscard]] const std::string& file() const noexcept { return file_; }
  [[nodiscard]] int line() const noexcept { return line_; }

  /// The same error located in \p file at \p line, unless it already names a file.
  [[nodiscard]] InputError locatedIn(const std::string& file, int line) const {
    if (!file_.empty()) return *this;
    return InputError(detail_, key_, file, line_ > 0 ? line_ : line);
  }
  /// The same error with \p prefix prepended to its key path ("robot" + "mass_kg").
  [[nodiscard]] InputError underKey(const std::string& prefix) const {
    return InputError(detail_, key_.empty() ? prefix : prefix + "." + key_, file_, line_);
  }

 private:
  static std::string format(const std::string& what, const std::string& key,
                            const std::string& file, int line) {
    std::string out;
    if (!file.empty()) {
      out += file;
      if (line > 0) out += ":" + std::to_string(line);
      out += ": ";
    }
    if (!key.empty()) {
      out += '\'';
      out += key;
      out += "' ";
    }
    out += what;
    return out;
  }

  std::string detail_;
  std::string key_;
  std::string file_;
  int line_{0};
};

}  // namespace cliffhop
