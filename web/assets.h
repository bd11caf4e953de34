#pragma once
// The browser page's files (web/), compiled into the binary: HTML, script, style sheets, and the
// npm assets they load (uPlot, Swagger UI), each by the URL path it is served at.

#include <span>
#include <string_view>

namespace subfdc::web {

struct Asset {
  std::string_view path;          ///< URL path: "/", "/docs", "/ui/app.js", ...
  std::string_view content_type;  ///< Content-Type header value.
  std::string_view body;          ///< The file's bytes, as built.
};

/// Every asset, in the order web/CMakeLists.txt lists them.
std::span<const Asset> Assets();

/// The asset served at `path`, or nullptr when none is.
const Asset* FindAsset(std::string_view path);

}  // namespace subfdc::web
