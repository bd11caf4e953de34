#include "api/openapi.h"

namespace subfdc::api {

extern const char kOpenApiText[];

std::string_view OpenApiText() {
  return kOpenApiText;
}

}  // namespace subfdc::api
