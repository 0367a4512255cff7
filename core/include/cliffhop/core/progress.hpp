#pragma once
/// \file progress.hpp
/// Progress of a long run, reported to whoever started it: the share done, in [0, 1], and what
/// the run is at when there is more to say ("37 hops, 4.2 of 10 m"; empty otherwise). One
/// callback type for every long job of the toolkit: generating or importing a terrain,
/// planning, simulating, Monte Carlo, the trade study, the report. It is called on the thread
/// that runs the job; an empty function is never called.

#include <functional>
#include <string>

namespace cliffhop {

/// Called as a long run goes: \p fraction done in [0, 1], \p what it is at (may be empty).
using ProgressFn = std::function<void(double fraction, const std::string& what)>;

}  // namespace cliffhop
