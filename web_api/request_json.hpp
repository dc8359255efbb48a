// Reading a request's JSON body, with every fault an ApiError: 415 when the
// body is not declared JSON, 400 when it does not parse (with the byte
// offset), is nested deeper than kMaxJsonDepth, or holds a number beyond a
// double's range (naming the field); its fields are read with sim/'s strict
// ObjectReader.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

#include "sim/json/object_reader.hpp"

namespace plansim::web_api {

// Deeper than any request of ours needs (a mission spec is 4 levels deep).
inline constexpr std::size_t kMaxJsonDepth = 64;

// An empty body reads as {} (every field of our requests is optional or checked after).
nlohmann::json parse_json_body(std::string_view content_type, std::string_view body);

// Request bodies are read with sim::ObjectReader (strict, the field's path in
// every error; the router answers its FieldError with 400 invalid_field).
// A required string no longer than `max_length` bytes: longer is 413.
std::string bounded_string(sim::ObjectReader& fields, const std::string& key, std::size_t max_length);

// A path segment of digits ("0000000001") as an index; 404 naming `what`
// when it does not fit one.
std::size_t path_index(const std::string& digits, const std::string& what);

// A query parameter as an integer in [min, max]; `fallback` when absent.
std::int64_t query_integer(const std::string& name, const std::string& text, bool present,
                           std::int64_t fallback, std::int64_t min, std::int64_t max);

}  // namespace plansim::web_api
