#include "sim/json/object_reader.hpp"

#include <cmath>
#include <cstdio>

namespace plansim::sim {
namespace {

std::string shortest(double d) {
    char out[32];
    std::snprintf(out, sizeof out, "%.15g", d);
    return out;
}

}  // namespace

FieldError::FieldError(std::string field, const std::string& message)
    : std::invalid_argument(field + ": " + message), field_(std::move(field)), message_(message) {}

void fail_field(const std::string& path, const std::string& message) { throw FieldError(path, message); }

ObjectReader::ObjectReader(const nlohmann::json& object, std::string path)
    : object_(object), path_(std::move(path)) {
    if (!object_.is_object()) fail_field(path_.empty() ? "body" : path_, "must be a JSON object");
}

const nlohmann::json* ObjectReader::find(const std::string& key) {
    read_.insert(key);
    auto it = object_.find(key);
    return it == object_.end() || it->is_null() ? nullptr : &*it;
}

bool ObjectReader::has(const std::string& key) const {
    auto it = object_.find(key);
    return it != object_.end() && !it->is_null();
}

std::string ObjectReader::path_of(const std::string& key) const {
    return path_.empty() ? key : path_ + "." + key;
}

void ObjectReader::fail(const std::string& key, const std::string& message) const {
    fail_field(path_of(key), message);
}

std::optional<std::string> ObjectReader::string(const std::string& key) {
    const nlohmann::json* v = find(key);
    if (!v) return std::nullopt;
    if (!v->is_string()) fail(key, "must be a string");
    return v->get<std::string>();
}

std::string ObjectReader::required_string(const std::string& key) {
    auto s = string(key);
    if (!s) fail(key, "is required");
    return *s;
}

std::optional<bool> ObjectReader::boolean(const std::string& key) {
    const nlohmann::json* v = find(key);
    if (!v) return std::nullopt;
    if (!v->is_boolean()) fail(key, "must be true or false");
    return v->get<bool>();
}

std::optional<double> ObjectReader::number(const std::string& key, double min, double max) {
    const nlohmann::json* v = find(key);
    if (!v) return std::nullopt;
    if (!v->is_number()) fail(key, "must be a number");
    const double d = v->get<double>();
    if (!std::isfinite(d) || d < min || d > max) {
        const bool bounded =
            min > std::numeric_limits<double>::lowest() || max < std::numeric_limits<double>::max();
        fail(key, bounded ? "must be between " + shortest(min) + " and " + shortest(max)
                          : "must be a finite number");
    }
    return d;
}

std::optional<std::int64_t> ObjectReader::integer(const std::string& key, std::int64_t min,
                                                  std::int64_t max) {
    const nlohmann::json* v = find(key);
    if (!v) return std::nullopt;
    const std::string range = "must be between " + std::to_string(min) + " and " + std::to_string(max);
    if (!v->is_number_integer()) fail(key, "must be an integer");
    if (v->is_number_unsigned() && v->get<std::uint64_t>() > static_cast<std::uint64_t>(max))
        fail(key, range);
    const auto i = v->get<std::int64_t>();
    if (i < min || i > max) fail(key, range);
    return i;
}

std::optional<std::uint64_t> ObjectReader::unsigned_integer(const std::string& key) {
    const nlohmann::json* v = find(key);
    if (!v) return std::nullopt;
    // A parser stores 1 as unsigned; a document built in code may hold it signed.
    const bool non_negative =
        v->is_number_unsigned() || (v->is_number_integer() && v->get<std::int64_t>() >= 0);
    if (!non_negative) fail(key, "must be a non-negative integer");
    return v->get<std::uint64_t>();
}

void ObjectReader::finish() const {
    for (const auto& [key, value] : object_.items())
        if (!read_.count(key)) fail(key, "unknown field");
}

}  // namespace plansim::sim
