#include "web_api/schema_check.hpp"

#include <algorithm>
#include <sstream>
#include <stdexcept>

namespace plansim::web_api {
namespace {

std::vector<std::string> split_path(const std::string& path) {
    std::vector<std::string> parts;
    std::stringstream in(path);
    std::string part;
    while (std::getline(in, part, '/'))
        if (!part.empty()) parts.push_back(part);
    return parts;
}

bool matches_type(const std::string& type, const nlohmann::json& v) {
    if (type == "object") return v.is_object();
    if (type == "array") return v.is_array();
    if (type == "string") return v.is_string();
    if (type == "integer") return v.is_number_integer();
    if (type == "number") return v.is_number();
    if (type == "boolean") return v.is_boolean();
    return false;
}

}  // namespace

OpenApiDocument::OpenApiDocument(nlohmann::json document) : doc_(std::move(document)) {
    if (!doc_.contains("paths")) throw std::invalid_argument("OpenAPI document without paths");
}

std::string OpenApiDocument::match_path(const std::string& path) const {
    auto parts = split_path(path);
    std::string best;
    int best_literals = -1;
    for (const auto& [templ, item] : doc_["paths"].items()) {
        auto tparts = split_path(templ);
        if (tparts.size() != parts.size()) continue;
        int literals = 0;
        bool ok = true;
        for (std::size_t i = 0; i < parts.size() && ok; ++i) {
            if (tparts[i].front() == '{') continue;
            ok = tparts[i] == parts[i];
            ++literals;
        }
        // "/missions/{id}/kb/types" over a more general template.
        if (ok && literals > best_literals) {
            best = templ;
            best_literals = literals;
        }
    }
    return best;
}

const nlohmann::json& OpenApiDocument::resolve(const nlohmann::json& schema) const {
    const nlohmann::json* s = &schema;
    while (s->is_object() && s->contains("$ref")) {
        std::string ref = (*s)["$ref"];
        if (ref.rfind("#/", 0) != 0) throw std::invalid_argument("non-local $ref " + ref);
        s = &doc_.at(nlohmann::json::json_pointer(ref.substr(1)));
    }
    return *s;
}

std::vector<std::string> OpenApiDocument::check(const nlohmann::json& schema,
                                                const nlohmann::json& value) const {
    std::vector<std::string> faults;
    check_into(schema, value, "$", faults);
    return faults;
}

void OpenApiDocument::check_into(const nlohmann::json& schema_in, const nlohmann::json& v,
                                 const std::string& where, std::vector<std::string>& faults) const {
    const nlohmann::json& s = resolve(schema_in);
    if (!s.is_object()) return;
    if (v.is_null()) {
        if (!s.value("nullable", false) && s.contains("type"))
            faults.push_back(where + ": null where " + s["type"].get<std::string>() + " expected");
        return;
    }
    if (s.contains("allOf"))
        for (const auto& sub : s["allOf"]) check_into(sub, v, where, faults);
    for (const char* key : {"oneOf", "anyOf"}) {
        if (!s.contains(key)) continue;
        int matching = 0;
        for (const auto& sub : s[key]) matching += check(sub, v).empty() ? 1 : 0;
        bool ok = std::string(key) == "oneOf" ? matching == 1 : matching >= 1;
        if (!ok) faults.push_back(where + ": matches " + std::to_string(matching) + " of " + key);
    }
    if (s.contains("type") && !matches_type(s["type"], v)) {
        faults.push_back(where + ": " + std::string(v.type_name()) + " where " +
                         s["type"].get<std::string>() + " expected");
        return;
    }
    if (s.contains("enum") && std::find(s["enum"].begin(), s["enum"].end(), v) == s["enum"].end())
        faults.push_back(where + ": " + v.dump() + " is not one of " + s["enum"].dump());
    if (v.is_number()) {
        if (s.contains("minimum") && v.get<double>() < s["minimum"].get<double>())
            faults.push_back(where + ": below the minimum " + s["minimum"].dump());
        if (s.contains("maximum") && v.get<double>() > s["maximum"].get<double>())
            faults.push_back(where + ": above the maximum " + s["maximum"].dump());
    }
    if (v.is_array() && s.contains("items"))
        for (std::size_t i = 0; i < v.size(); ++i)
            check_into(s["items"], v[i], where + "[" + std::to_string(i) + "]", faults);
    if (!v.is_object()) return;
    for (const auto& r : s.value("required", nlohmann::json::array()))
        if (!v.contains(r.get<std::string>()))
            faults.push_back(where + ": lacks the required field '" + r.get<std::string>() + "'");
    const auto props = s.value("properties", nlohmann::json::object());
    for (const auto& [key, value] : v.items()) {
        if (props.contains(key)) {
            check_into(props[key], value, where + "." + key, faults);
        } else if (s.contains("additionalProperties")) {
            const auto& extra = s["additionalProperties"];
            if (extra.is_boolean() && !extra.get<bool>())
                faults.push_back(where + ": field '" + key + "' is not in the schema");
            else if (extra.is_object())
                check_into(extra, value, where + "." + key, faults);
        }
    }
}

std::vector<std::string> OpenApiDocument::check_response(const std::string& method, const std::string& path,
                                                         int status, const std::string& media_type,
                                                         const nlohmann::json& body) const {
    std::string templ = match_path(path);
    if (templ.empty()) return {path + ": no such path in the document"};
    std::string m = method;
    std::transform(m.begin(), m.end(), m.begin(), ::tolower);
    const auto& item = doc_["paths"][templ];
    if (!item.contains(m)) return {method + " " + templ + ": not documented"};
    const auto& responses = item[m]["responses"];
    std::string code = std::to_string(status);
    const nlohmann::json* response = nullptr;
    if (responses.contains(code))
        response = &responses[code];
    else if (responses.contains("default"))
        response = &responses["default"];
    if (!response) return {method + " " + templ + ": status " + code + " is not documented"};
    const nlohmann::json& r = resolve(*response);
    if (!r.contains("content")) {
        if (body.is_null()) return {};
        return {method + " " + templ + " " + code + ": documents no body"};
    }
    if (!r["content"].contains(media_type))
        return {method + " " + templ + " " + code + ": media type " + media_type + " is not documented"};
    const auto& content = r["content"][media_type];
    if (!content.contains("schema") || media_type != "application/json") return {};
    std::vector<std::string> faults;
    check_into(content["schema"], body, method + " " + templ + " " + code + " $", faults);
    return faults;
}

}  // namespace plansim::web_api
