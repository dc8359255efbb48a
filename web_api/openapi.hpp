// The OpenAPI 3 document of the API (web_api/openapi.json, compiled in).
#pragma once

#include <string_view>

namespace plansim::web_api {

std::string_view openapi_document();

}  // namespace plansim::web_api
