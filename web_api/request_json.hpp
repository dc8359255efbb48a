// Reading a request's JSON body, with every fault an ApiError: 415 when the
// body is not declared JSON, 400 when it does not parse (with the byte
// offset); its fields are read with sim/'s strict ObjectReader.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

#include "sim/json/object_reader.hpp"

namespace plansim::web_api {

// An empty body reads as {} (every field of our requests is optional or checked after).
nlohmann::json parse_json_body(std::string_view content_type, std::string_view body);

// Request bodies are read with sim::ObjectReader (strict, the field's path in
// every error; the router answers its FieldError with 400 invalid_field).
// A required string no longer than `max_length` bytes: longer is 413.
std::string bounded_string(sim::ObjectReader& fields, const std::string& key, std::size_t max_length);

// A query parameter as an integer in [min, max]; `fallback` when absent.
std::int64_t query_integer(const std::string& name, const std::string& text, bool present,
                           std::int64_t fallback, std::int64_t min, std::int64_t max);

}  // namespace plansim::web_api
