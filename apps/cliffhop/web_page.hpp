#pragma once
// A self-contained HTML page from an embedded template, an embedded JavaScript bundle and the
// page's data as JSON: nothing is loaded from elsewhere when the page is opened.
//
// A template (web/<name>.html) holds three markers, the last two once:
//   {{TITLE}}             the page title, HTML-escaped (anywhere, any number of times)
//   <!--CLIFFHOP_DATA-->  <script type="application/json" id="cliffhop-data">DATA</script>
//   <!--CLIFFHOP_SCRIPT-->  <script>BUNDLE</script>
// and the bundle reads its data with
//   JSON.parse(document.getElementById("cliffhop-data").textContent).

#include <filesystem>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

namespace cliffhop::app {

/// The page of template \p template_name and bundle \p bundle_name (web assets, e.g.
/// "replay.html" and "replay.js") with \p data embedded. Every '<' in the JSON text is written
/// as \\u003c, so no string in the data can end its <script> element.
[[nodiscard]] std::string renderWebPage(std::string_view template_name,
                                        std::string_view bundle_name, const std::string& title,
                                        const nlohmann::ordered_json& data);

/// \ref renderWebPage written to \p path atomically; InputError naming \p option and the path
/// when it cannot be written.
void writeWebPage(const std::filesystem::path& path, const std::string& option,
                  std::string_view template_name, std::string_view bundle_name,
                  const std::string& title, const nlohmann::ordered_json& data);

}  // namespace cliffhop::app
