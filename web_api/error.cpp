#include "web_api/error.hpp"

namespace plansim::web_api {

nlohmann::json error_body(const std::string& code, const std::string& message,
                          const nlohmann::json& details) {
    nlohmann::json error = details.is_object() ? details : nlohmann::json::object();
    error["code"] = code;
    error["message"] = message;
    return {{"error", error}};
}

nlohmann::json ApiError::body() const { return error_body(code_, what(), details_); }

ApiError ApiError::invalid_field(const std::string& field, const std::string& message) {
    return ApiError(400, "invalid_field", field + ": " + message, {{"field", field}});
}

ApiError ApiError::not_found(const std::string& what) {
    return ApiError(404, "not_found", what + " not found");
}

ApiError ApiError::conflict(const std::string& message) { return ApiError(409, "conflict", message); }

ApiError ApiError::busy(int status, const std::string& message, int retry_after_s) {
    return ApiError(status, status == 429 ? "too_many_requests" : "unavailable", message,
                    {{"retry_after_s", retry_after_s}});
}

}  // namespace plansim::web_api
