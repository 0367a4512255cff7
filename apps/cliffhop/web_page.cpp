// Self-contained HTML pages: template + bundle + data (web_page.hpp).

#include "web_page.hpp"

#include <stdexcept>

#include "cliffhop/core/atomic_file.hpp"
#include "cliffhop/core/error.hpp"
#include "web_assets.hpp"

namespace cliffhop::app {
namespace {

std::string escapeHtml(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

// Replace the one occurrence of \p marker in \p page by \p text.
void replaceOnce(std::string& page, std::string_view marker, std::string_view text,
                 std::string_view template_name) {
  const auto at = page.find(marker);
  if (at == std::string::npos || page.find(marker, at + marker.size()) != std::string::npos) {
    throw std::logic_error("web template '" + std::string(template_name) + "' must hold '" +
                           std::string(marker) + "' exactly once");
  }
  page.replace(at, marker.size(), text);
}

// Replace every occurrence (at least one) of \p marker in \p page by \p text.
void replaceAll(std::string& page, std::string_view marker, std::string_view text,
                std::string_view template_name) {
  auto at = page.find(marker);
  if (at == std::string::npos) {
    throw std::logic_error("web template '" + std::string(template_name) + "' must hold '" +
                           std::string(marker) + "'");
  }
  for (; at != std::string::npos; at = page.find(marker, at + text.size())) {
    page.replace(at, marker.size(), text);
  }
}

}  // namespace

std::string renderWebPage(std::string_view template_name, std::string_view bundle_name,
                          const std::string& title, const nlohmann::ordered_json& data) {
  std::string page(webAsset(template_name));
  const std::string json = data.dump();
  std::string safe;
  safe.reserve(json.size() + 64);
  for (const char c : json) {
    if (c == '<') {
      safe += "\\u003c";  // only inside strings: '<' is no JSON token
    } else {
      safe += c;
    }
  }
  replaceAll(page, "{{TITLE}}", escapeHtml(title), template_name);
  replaceOnce(page, "<!--CLIFFHOP_DATA-->",
              "<script type=\"application/json\" id=\"cliffhop-data\">" + safe + "</script>",
              template_name);
  const std::string_view bundle = webAsset(bundle_name);
  std::string script;
  script.reserve(bundle.size() + 32);
  script += "<script>";
  script += bundle;
  script += "</script>";
  replaceOnce(page, "<!--CLIFFHOP_SCRIPT-->", script, template_name);
  return page;
}

void writeWebPage(const std::filesystem::path& path, const std::string& option,
                  std::string_view template_name, std::string_view bundle_name,
                  const std::string& title, const nlohmann::ordered_json& data) {
  const std::string page = renderWebPage(template_name, bundle_name, title, data);
  try {
    writeTextFileAtomically(path, page);
  } catch (const InputError& e) {
    throw InputError(e.detail(), option, path.string());
  }
}

}  // namespace cliffhop::app
