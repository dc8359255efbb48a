// Conformance of a response to the OpenAPI document: finds the operation a
// concrete request hits ("/missions/m000001/events" is "/missions/{id}/events")
// and checks a JSON value against the response's schema. The subset of JSON
// Schema that openapi.json uses: type, nullable, properties, required,
// additionalProperties, items, enum, minimum, maximum, oneOf, anyOf, allOf and
// local $ref. The contract tests use it on every response they get.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace plansim::web_api {

class OpenApiDocument {
public:
    explicit OpenApiDocument(nlohmann::json document);

    // The path template matching `path` (query excluded); empty when none does.
    std::string match_path(const std::string& path) const;

    // The faults of `body` against the response schema of (method, path,
    // status, media type): empty when it conforms. An undocumented operation,
    // status or media type is itself a fault.
    std::vector<std::string> check_response(const std::string& method, const std::string& path, int status,
                                            const std::string& media_type, const nlohmann::json& body) const;

    // The faults of `value` against `schema` (which may be a $ref).
    std::vector<std::string> check(const nlohmann::json& schema, const nlohmann::json& value) const;

    const nlohmann::json& json() const { return doc_; }

private:
    void check_into(const nlohmann::json& schema, const nlohmann::json& value, const std::string& where,
                    std::vector<std::string>& faults) const;
    const nlohmann::json& resolve(const nlohmann::json& schema) const;

    nlohmann::json doc_;
};

}  // namespace plansim::web_api
