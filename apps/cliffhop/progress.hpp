#pragma once
/// \file progress.hpp
/// Progress of a long command on stderr. Progress: redrawn in place on a terminal (after
/// 0.3 s), lines in a log once the run has taken more than a second (every 10 % of a fraction,
/// every step named); nothing for short runs. A line ends with the time so far, "(1.2 s)".
/// StatusLine: what the run is doing, at most every 0.2 s on a terminal and every 2 s in a log.

#include <unistd.h>

#include <chrono>
#include <iostream>
#include <string>
#include <utility>

#include "cliffhop/core/format.hpp"
#include "cliffhop/core/progress.hpp"

namespace cliffhop::app {

class Progress {
 public:
  /// Lines start with \p label, e.g. "montecarlo: 40 % (2.1 s)".
  explicit Progress(std::string label)
      : label_(std::move(label)), tty_(isatty(STDERR_FILENO) == 1), start_(Clock::now()) {}
  ~Progress() {
    if (drawn_) std::cerr << '\n';
  }
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  /// The share of the run done, in [0, 1].
  void operator()(double fraction) {
    const int percent = static_cast<int>(fraction * 100.0);
    const bool next_decile = percent / 10 > last_decile_;
    if (next_decile) last_decile_ = percent / 10;
    show(std::to_string(percent) + " %", tty_ || next_decile);
  }

  /// The step the run is at.
  void step(const std::string& what) { show(what, true); }

 private:
  using Clock = std::chrono::steady_clock;

  void show(const std::string& what, bool log_it) {
    const double elapsed = std::chrono::duration<double>(Clock::now() - start_).count();
    if (elapsed < (tty_ ? 0.3 : 1.0) && !drawn_) return;
    const std::string line = label_ + ": " + what + " (" + formatNumber(elapsed, 2) + " s)";
    if (tty_) {
      std::cerr << '\r' << line << "      " << std::flush;
      drawn_ = true;
    } else if (log_it && elapsed >= 1.0) {
      std::cerr << line << '\n';
    }
  }

  std::string label_;
  bool tty_;
  Clock::time_point start_;
  bool drawn_{false};
  int last_decile_{0};
};

/// The latest message of a run, for a run whose steps say more than a fraction: redrawn in
/// place on a terminal at most every 0.2 s, a line in a log at most every 2 s, none at the
/// start. finish() wipes the terminal's line before the run's own output.
class StatusLine {
 public:
  /// Messages are shown as "label: what".
  explicit StatusLine(std::string label)
      : label_(std::move(label)),
        tty_(isatty(STDERR_FILENO) != 0),
        start_(Clock::now()),
        last_(start_) {}
  StatusLine(const StatusLine&) = delete;
  StatusLine& operator=(const StatusLine&) = delete;

  /// Show \p what, unless the last message is too recent.
  void operator()(double /*fraction*/, const std::string& what) {
    const auto now = Clock::now();
    if (now - last_ < std::chrono::milliseconds(tty_ ? 200 : 2000)) return;
    last_ = now;
    std::cerr << (tty_ ? "\r" : "") << label_ << ": " << what << (tty_ ? "   " : "\n")
              << std::flush;
  }

  /// This line as the callback of a library's run; it must outlive the run.
  [[nodiscard]] ProgressFn callback() {
    return [this](double fraction, const std::string& what) { (*this)(fraction, what); };
  }

  /// Whether stderr is a terminal (where a message may be redrawn in place).
  [[nodiscard]] bool tty() const { return tty_; }

  /// Wipe the terminal's line; in a log the lines stay.
  void finish() const {
    if (tty_) std::cerr << "\r" << std::string(60, ' ') << "\r";
  }

  /// Time since the line was made [s].
  [[nodiscard]] double seconds() const {
    return std::chrono::duration<double>(Clock::now() - start_).count();
  }

 private:
  using Clock = std::chrono::steady_clock;

  std::string label_;
  bool tty_;
  Clock::time_point start_;
  Clock::time_point last_;
};

}  // namespace cliffhop::app
