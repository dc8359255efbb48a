#pragma once
// The robot's message: a template such as
//   "Attention students of room {room}: {minutes} minutes remain in your exam"
// whose slots are a room's spoken name and a number of minutes. The template
// expands to the text the robot says, reads a heard sentence back into its
// slots, and writes the JSGF grammar the recogniser listens with: the
// template's words with every room and every number 1..99 in the slots, so
// the recogniser can hear a wrong room or a wrong number, not only the
// expected sentence.
#include <optional>
#include <string>
#include <vector>

namespace plansim::speech {

struct Message {
    std::string room;  // one of the template's room names; empty when it has no {room}
    int minutes = 0;   // 1..99
    bool operator==(const Message&) const = default;
};

// Lower-case words, punctuation dropped: how texts are compared.
std::vector<std::string> words_of(const std::string& text);
// words[from, to) as one text, a space between each two.
std::string joined(const std::vector<std::string>& words, std::size_t from, std::size_t to);

class MessageTemplate {
public:
    static constexpr const char* exam_reminder =
        "Attention students of room {room}: {minutes} minutes remain in your exam.";

    // rooms: the spoken names the {room} slot may take (words, e.g. "one",
    // "library"). Throws std::invalid_argument when the pattern lacks
    // {minutes}, has {room} but no rooms, or has an unknown {slot}.
    MessageTemplate(std::string pattern, std::vector<std::string> rooms);

    // Throws std::invalid_argument for an unknown room or minutes outside 1..99.
    std::string text(const Message& message) const;

    // The slots of a heard sentence, when it has the template's shape.
    std::optional<Message> parse(const std::string& heard) const;

    std::string jsgf() const;

    // Every word the grammar can produce (for the recogniser's dictionary check).
    std::vector<std::string> vocabulary() const;

    const std::vector<std::string>& rooms() const { return rooms_; }
    bool has_room() const { return has_room_; }

private:
    struct Piece {
        enum Kind { literal, room, minutes } kind;
        std::string word;  // for Kind::literal
    };
    void validate(const Message& message) const;

    std::string pattern_;
    std::vector<std::string> rooms_;
    std::vector<Piece> pieces_;
    bool has_room_ = false;
};

}  // namespace plansim::speech
