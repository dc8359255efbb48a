// Reading a request's JSON body and its fields, with every fault an ApiError:
// 415 when the body is not declared JSON, 400 when it does not parse (with the
// byte offset) or a field is missing, of the wrong type or out of range (the
// error names the field by its path, "planner.time_limit_s").
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

namespace plansim::web_api {

// An empty body reads as {} (every field of our requests is optional or checked after).
nlohmann::json parse_json_body(std::string_view content_type, std::string_view body);

// A JSON object's fields, read with their path for error messages. Unknown
// fields are refused, so a typo ("goal" for "goals") is not silently ignored.
class JsonFields {
public:
    JsonFields(const nlohmann::json& object, std::string path);

    std::optional<std::string> string(const std::string& key, std::size_t max_length) const;
    std::string required_string(const std::string& key, std::size_t max_length) const;
    std::optional<double> number(const std::string& key, double min, double max) const;
    std::optional<std::int64_t> integer(const std::string& key, std::int64_t min,
                                        std::int64_t max) const;
    std::optional<bool> boolean(const std::string& key) const;
    const nlohmann::json* find(const std::string& key) const;
    std::string path_of(const std::string& key) const;
    void refuse_unknown(std::initializer_list<std::string_view> known) const;

private:
    const nlohmann::json& object_;
    std::string path_;
};

// A query parameter as an integer in [min, max]; `fallback` when absent.
std::int64_t query_integer(const std::string& name, const std::string& text, bool present,
                           std::int64_t fallback, std::int64_t min, std::int64_t max);

}  // namespace plansim::web_api
