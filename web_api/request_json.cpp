#include "web_api/request_json.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>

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
        if (!j.is_object())
            throw ApiError(400, "invalid_json", "the body must be a JSON object");
        return j;
    } catch (const nlohmann::json::parse_error& e) {
        throw ApiError(400, "invalid_json", std::string("the body is not JSON: ") + e.what(),
                       {{"offset", e.byte}});
    }
}

JsonFields::JsonFields(const nlohmann::json& object, std::string path)
    : object_(object), path_(std::move(path)) {
    if (!object_.is_object())
        throw ApiError::invalid_field(path_.empty() ? "body" : path_, "must be an object");
}

std::string JsonFields::path_of(const std::string& key) const {
    return path_.empty() ? key : path_ + "." + key;
}

const nlohmann::json* JsonFields::find(const std::string& key) const {
    auto it = object_.find(key);
    if (it == object_.end() || it->is_null()) return nullptr;
    return &*it;
}

std::optional<std::string> JsonFields::string(const std::string& key,
                                              std::size_t max_length) const {
    const nlohmann::json* v = find(key);
    if (!v) return std::nullopt;
    if (!v->is_string()) throw ApiError::invalid_field(path_of(key), "must be a string");
    const auto& s = v->get_ref<const std::string&>();
    if (s.size() > max_length)
        throw ApiError(413, "too_large",
                       path_of(key) + ": longer than the limit of " +
                           std::to_string(max_length) + " bytes",
                       {{"field", path_of(key)}, {"limit", max_length}});
    return s;
}

std::string JsonFields::required_string(const std::string& key, std::size_t max_length) const {
    auto s = string(key, max_length);
    if (!s) throw ApiError::invalid_field(path_of(key), "is required");
    return *s;
}

std::optional<double> JsonFields::number(const std::string& key, double min, double max) const {
    const nlohmann::json* v = find(key);
    if (!v) return std::nullopt;
    if (!v->is_number()) throw ApiError::invalid_field(path_of(key), "must be a number");
    double d = v->get<double>();
    if (!std::isfinite(d) || d < min || d > max) {
        char range[96];
        std::snprintf(range, sizeof range, "must be between %g and %g", min, max);
        throw ApiError::invalid_field(path_of(key), range);
    }
    return d;
}

std::optional<std::int64_t> JsonFields::integer(const std::string& key, std::int64_t min,
                                                std::int64_t max) const {
    const nlohmann::json* v = find(key);
    if (!v) return std::nullopt;
    if (!v->is_number_integer())
        throw ApiError::invalid_field(path_of(key), "must be an integer");
    if (v->is_number_unsigned() && v->get<std::uint64_t>() > static_cast<std::uint64_t>(max))
        throw ApiError::invalid_field(path_of(key), "must be at most " + std::to_string(max));
    std::int64_t i = v->get<std::int64_t>();
    if (i < min || i > max)
        throw ApiError::invalid_field(path_of(key), "must be between " + std::to_string(min) +
                                                        " and " + std::to_string(max));
    return i;
}

std::optional<bool> JsonFields::boolean(const std::string& key) const {
    const nlohmann::json* v = find(key);
    if (!v) return std::nullopt;
    if (!v->is_boolean()) throw ApiError::invalid_field(path_of(key), "must be true or false");
    return v->get<bool>();
}

void JsonFields::refuse_unknown(std::initializer_list<std::string_view> known) const {
    for (const auto& [key, value] : object_.items()) {
        if (std::find(known.begin(), known.end(), key) == known.end())
            throw ApiError::invalid_field(path_of(key), "is not a known field");
    }
}

std::int64_t query_integer(const std::string& name, const std::string& text, bool present,
                           std::int64_t fallback, std::int64_t min, std::int64_t max) {
    if (!present) return fallback;
    std::int64_t value = 0;
    auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
    if (ec != std::errc() || end != text.data() + text.size() || value < min || value > max)
        throw ApiError::invalid_field(name, "must be an integer between " + std::to_string(min) +
                                                " and " + std::to_string(max));
    return value;
}

}  // namespace plansim::web_api
