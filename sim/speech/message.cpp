#include "sim/speech/message.hpp"

#include <algorithm>
#include <cctype>
#include <set>
#include <stdexcept>

#include "sim/speech/spoken_number.hpp"

namespace plansim::speech {
namespace {

bool is_word_char(char c) { return std::isalpha(static_cast<unsigned char>(c)) || c == '\''; }

}  // namespace

std::string joined(const std::vector<std::string>& words, std::size_t from, std::size_t to) {
    std::string s;
    for (std::size_t i = from; i < to; ++i) s += (i > from ? " " : "") + words[i];
    return s;
}

std::vector<std::string> words_of(const std::string& text) {
    std::vector<std::string> words;
    std::string current;
    for (char c : text) {
        if (is_word_char(c)) {
            current += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
        } else if (!current.empty()) {
            words.push_back(std::move(current));
            current.clear();
        }
    }
    if (!current.empty()) words.push_back(std::move(current));
    return words;
}

MessageTemplate::MessageTemplate(std::string pattern, std::vector<std::string> rooms)
    : pattern_(std::move(pattern)) {
    for (const std::string& room : rooms) {
        const auto words = words_of(room);
        if (words.empty()) throw std::invalid_argument("message template: a room name has no words");
        rooms_.push_back(joined(words, 0, words.size()));
    }
    bool has_minutes = false;
    std::size_t at = 0;
    while (at < pattern_.size()) {
        const std::size_t open = pattern_.find('{', at);
        for (const std::string& w :
             words_of(pattern_.substr(at, open == std::string::npos ? open : open - at)))
            pieces_.push_back({Piece::literal, w});
        if (open == std::string::npos) break;
        const std::size_t close = pattern_.find('}', open);
        if (close == std::string::npos)
            throw std::invalid_argument("message template: '{' at column " + std::to_string(open + 1) +
                                        " is not closed: \"" + pattern_ + "\"");
        const std::string slot = pattern_.substr(open + 1, close - open - 1);
        if (slot == "room") {
            pieces_.push_back({Piece::room, {}});
            has_room_ = true;
        } else if (slot == "minutes") {
            pieces_.push_back({Piece::minutes, {}});
            has_minutes = true;
        } else {
            throw std::invalid_argument("message template: unknown slot {" + slot +
                                        "} (known: {room}, {minutes}) in \"" + pattern_ + "\"");
        }
        at = close + 1;
    }
    if (!has_minutes)
        throw std::invalid_argument("message template: no {minutes} slot in \"" + pattern_ + "\"");
    if (has_room_ && rooms_.empty())
        throw std::invalid_argument("message template: has a {room} slot but no room names");
}

void MessageTemplate::validate(const Message& message) const {
    if (message.minutes < 1 || message.minutes > max_spoken_number)
        throw std::invalid_argument("message: minutes " + std::to_string(message.minutes) + " outside 1.." +
                                    std::to_string(max_spoken_number));
    if (has_room_ && std::find(rooms_.begin(), rooms_.end(), message.room) == rooms_.end())
        throw std::invalid_argument("message: unknown room '" + message.room + "'");
}

std::string MessageTemplate::text(const Message& message) const {
    validate(message);
    std::string out;
    std::size_t at = 0;
    while (at < pattern_.size()) {
        const std::size_t open = pattern_.find('{', at);
        out += pattern_.substr(at, open == std::string::npos ? open : open - at);
        if (open == std::string::npos) break;
        const std::size_t close = pattern_.find('}', open);
        out += pattern_.compare(open, close - open + 1, "{room}") == 0 ? message.room
                                                                       : spoken_number(message.minutes);
        at = close + 1;
    }
    return out;
}

std::optional<Message> MessageTemplate::parse(const std::string& heard) const {
    const auto words = words_of(heard);
    Message message;
    std::size_t at = 0;
    for (const Piece& piece : pieces_) {
        switch (piece.kind) {
            case Piece::literal:
                if (at >= words.size() || words[at] != piece.word) return std::nullopt;
                ++at;
                break;
            case Piece::room: {
                // The longest room name that fits, so "room ten b" beats "room ten".
                std::size_t best = 0;
                for (const std::string& room : rooms_) {
                    const std::size_t n = words_of(room).size();
                    if (n > best && at + n <= words.size() && joined(words, at, at + n) == room) {
                        best = n;
                        message.room = room;
                    }
                }
                if (best == 0) return std::nullopt;
                at += best;
                break;
            }
            case Piece::minutes: {
                const bool two = at + 2 <= words.size() && parse_spoken_number(joined(words, at, at + 2));
                const auto n =
                    parse_spoken_number(joined(words, at, std::min(words.size(), at + (two ? 2 : 1))));
                if (!n) return std::nullopt;
                message.minutes = *n;
                at += two ? 2 : 1;
                break;
            }
        }
    }
    if (at != words.size()) return std::nullopt;
    return message;
}

std::string MessageTemplate::jsgf() const {
    std::string body;
    for (const Piece& piece : pieces_)
        body += " " + (piece.kind == Piece::literal ? piece.word
                       : piece.kind == Piece::room  ? "<room>"
                                                    : "<minutes>");
    std::string g = "#JSGF V1.0;\ngrammar robot_message;\npublic <message> =" + body + ";\n";
    if (has_room_) {
        g += "<room> =";
        for (std::size_t i = 0; i < rooms_.size(); ++i) g += (i ? " | " : " ") + rooms_[i];
        g += ";\n";
    }
    g += "<minutes> =";
    for (int n = 1; n <= max_spoken_number; ++n) g += (n > 1 ? " | " : " ") + spoken_number(n);
    g += ";\n";
    return g;
}

std::vector<std::string> MessageTemplate::vocabulary() const {
    std::set<std::string> words;
    for (const Piece& piece : pieces_)
        if (piece.kind == Piece::literal) words.insert(piece.word);
    for (const std::string& room : rooms_)
        for (const std::string& w : words_of(room)) words.insert(w);
    for (int n = 1; n <= max_spoken_number; ++n)
        for (const std::string& w : words_of(spoken_number(n))) words.insert(w);
    return {words.begin(), words.end()};
}

}  // namespace plansim::speech
