#include "web_api/request_json.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <vector>

#include "web_api/error.hpp"

namespace plansim::web_api {
namespace {

// A pass over the body before it is parsed into a document: it refuses
// nesting deeper than kMaxJsonDepth (a document that deep would be built,
// and destroyed, by recursion: 100k levels overflow the stack) and says
// which field holds a number too large for a double (1e400), which the
// parser reports only by its byte offset. It builds nothing.
class BodyCheck : public nlohmann::json_sax<nlohmann::json> {
public:
    bool null() override { return value(); }
    bool boolean(bool) override { return value(); }
    bool number_integer(number_integer_t) override { return value(); }
    bool number_unsigned(number_unsigned_t) override { return value(); }
    bool number_float(number_float_t, const string_t&) override { return value(); }
    bool string(string_t&) override { return value(); }
    bool binary(binary_t&) override { return value(); }
    bool start_object(std::size_t) override { return open(false); }
    bool key(string_t& k) override {
        frames_.back().key = k;
        return true;
    }
    bool end_object() override { return close(); }
    bool start_array(std::size_t) override { return open(true); }
    bool end_array() override { return close(); }
    bool parse_error(std::size_t byte, const std::string&, const nlohmann::detail::exception& e) override {
        if (e.id == 406)  // out_of_range: number overflow
            throw ApiError::invalid_field(path(), "the number is too large (beyond a double's range)");
        throw ApiError(400, "invalid_json", std::string("the body is not JSON: ") + e.what(),
                       {{"offset", byte}});
    }

private:
    struct Frame {
        bool array = false;
        std::size_t index = 0;
        std::string key;
    };
    bool value() {
        if (!frames_.empty() && frames_.back().array) ++frames_.back().index;
        return true;
    }
    bool open(bool array) {
        if (frames_.size() >= kMaxJsonDepth)
            throw ApiError(400, "too_deep",
                           path() + ": nested deeper than " + std::to_string(kMaxJsonDepth) + " levels",
                           {{"field", path()}, {"limit", kMaxJsonDepth}});
        frames_.push_back({array, 0, ""});
        return true;
    }
    bool close() {
        frames_.pop_back();
        return value();
    }
    // "faults[0].at": where the parser is now.
    std::string path() const {
        std::string out;
        for (const Frame& f : frames_) {
            if (f.array) {
                out += "[" + std::to_string(f.index) + "]";
            } else if (!f.key.empty()) {
                out += (out.empty() ? "" : ".") + f.key;
            }
        }
        return out.empty() ? "body" : out;
    }
    std::vector<Frame> frames_;
};

}  // namespace

nlohmann::json parse_json_body(std::string_view content_type, std::string_view body) {
    if (body.empty()) return nlohmann::json::object();
    // "application/json; charset=utf-8" is JSON too, and media types are
    // case-insensitive (RFC 9110 8.3.1): "Application/JSON" as well.
    std::string media(content_type.substr(0, content_type.find(';')));
    while (!media.empty() && media.back() == ' ') media.pop_back();
    std::transform(media.begin(), media.end(), media.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    if (media != "application/json")
        throw ApiError(415, "unsupported_media_type",
                       "the body must be application/json, not '" + std::string(content_type) + "'");
    BodyCheck check;
    nlohmann::json::sax_parse(body, &check);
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

std::size_t path_index(const std::string& digits, const std::string& what) {
    std::size_t n = 0;
    auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), n);
    if (ec != std::errc() || end != digits.data() + digits.size())
        throw ApiError::not_found(what + " " + digits);
    return n;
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
