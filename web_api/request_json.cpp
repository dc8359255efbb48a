#include "web_api/request_json.hpp"

#include <charconv>

#include "web_api/error.hpp"

namespace plansim::web_api {

nlohmann::json parse_json_body(std::string_view content_type, std::string_view body) {
    if (body.empty()) return nlohmann::json::object();
    // "application/json; charset=utf-8" is JSON too.
    std::string_view media = content_type.substr(0, content_type.find(';'));
    while (!media.empty() && media.back() == ' ') media.remove_suffix(1);
    if (media != "application/json")
        throw ApiError(415, "unsupported_media_type",
                       "the body must be application/json, not '" + std::string(content_type) + "'");
    try {
        nlohmann::json j = nlohmann::json::parse(body);
        if (!j.is_object()) throw ApiError(400, "invalid_json", "the body must be a JSON object");
        return j;
    } catch (const nlohmann::json::parse_error& e) {
        throw ApiError(400, "invalid_json", std::string("the body is not JSON: ") + e.what(),
                       {{"offset", e.byte}});
    }
}

std::string bounded_string(sim::ObjectReader& fields, const std::string& key, std::size_t max_length) {
    const std::string s = fields.required_string(key);
    if (s.size() > max_length)
        throw ApiError(
            413, "too_large",
            fields.path_of(key) + ": longer than the limit of " + std::to_string(max_length) + " bytes",
            {{"field", fields.path_of(key)}, {"limit", max_length}});
    return s;
}

std::int64_t query_integer(const std::string& name, const std::string& text, bool present,
                           std::int64_t fallback, std::int64_t min, std::int64_t max) {
    if (!present) return fallback;
    std::int64_t value = 0;
    auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
    if (ec != std::errc() || end != text.data() + text.size() || value < min || value > max)
        throw ApiError::invalid_field(
            name, "must be an integer between " + std::to_string(min) + " and " + std::to_string(max));
    return value;
}

}  // namespace plansim::web_api
