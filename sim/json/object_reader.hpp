// The one strict reader of JSON objects that clients and files hand us (the
// mission spec, faults, request bodies, world files): each field is read by
// name with its type and range checked, an error names the field by its path
// ("faults[2].at"), and finish() refuses a field nobody read, so that a typo
// never silently falls back to a default. render/ keeps its own reader so that
// it depends on nothing of sim/.
#pragma once

#include <cstdint>
#include <limits>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>

#include <nlohmann/json.hpp>

namespace plansim::sim {

// A JSON field that does not fit: field() is its path, message() says why.
class FieldError : public std::invalid_argument {
public:
    FieldError(std::string field, const std::string& message);
    const std::string& field() const { return field_; }
    const std::string& message() const { return message_; }

private:
    std::string field_, message_;
};

class ObjectReader {
public:
    // `path` is the object's own path ("" for a whole body); throws FieldError
    // when `object` is not a JSON object.
    ObjectReader(const nlohmann::json& object, std::string path);

    // The field's value, marked as read; nullptr when absent or null.
    const nlohmann::json* find(const std::string& key);
    bool has(const std::string& key) const;
    std::string path_of(const std::string& key) const;
    [[noreturn]] void fail(const std::string& key, const std::string& message) const;

    std::optional<std::string> string(const std::string& key);
    std::string required_string(const std::string& key);
    std::optional<bool> boolean(const std::string& key);
    // Finite and in [min, max]; a number too large for a double is out of range.
    std::optional<double> number(const std::string& key, double min = std::numeric_limits<double>::lowest(),
                                 double max = std::numeric_limits<double>::max());
    std::optional<std::int64_t> integer(const std::string& key, std::int64_t min, std::int64_t max);
    std::optional<std::uint64_t> unsigned_integer(const std::string& key);

    // The first field not read is an error.
    void finish() const;

private:
    const nlohmann::json& object_;
    std::string path_;
    std::set<std::string> read_;
};

// The error a malformed top-level value gives, for readers of lists.
[[noreturn]] void fail_field(const std::string& path, const std::string& message);

}  // namespace plansim::sim
