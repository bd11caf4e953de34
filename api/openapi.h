#pragma once
// The OpenAPI 3.1 document of the service (api/openapi.json), compiled into the binary.

#include <string_view>

namespace subfdc::api {

/// The text of api/openapi.json as it was at build time.
std::string_view OpenApiText();

}  // namespace subfdc::api
