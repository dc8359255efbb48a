// Fuzz target: what the HTTP layer reads from a request before any route
// logic: the JSON body (nesting, numbers, encodings), a query parameter as an
// integer and a path segment as an index. Every fault must be an ApiError
// (a 4xx the router sends), nothing else.
#include <cstddef>
#include <cstdint>
#include <string>

#include "web_api/error.hpp"
#include "web_api/request_json.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string text(reinterpret_cast<const char*>(data), size);
    try {
        plansim::web_api::parse_json_body("application/json", text);
    } catch (const plansim::web_api::ApiError&) {
    }
    try {
        plansim::web_api::query_integer("limit", text, true, 50, 1, 1000);
    } catch (const plansim::web_api::ApiError&) {
    }
    try {
        plansim::web_api::path_index(text, "artifact");
    } catch (const plansim::web_api::ApiError&) {
    }
    return 0;
}
