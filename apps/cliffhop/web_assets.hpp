#pragma once
// The web assets embedded into the command at build time (cmake/CliffhopWeb.cmake): the
// JavaScript bundles built from web/src with esbuild, and the page templates of web/.

#include <string_view>

namespace cliffhop::app {

/// The bytes of the embedded asset \p name ("replay.js", "replay.html"); std::logic_error if
/// no such asset was embedded (a build mistake, not bad input).
[[nodiscard]] std::string_view webAsset(std::string_view name);

}  // namespace cliffhop::app
