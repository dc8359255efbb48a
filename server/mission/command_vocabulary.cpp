#include "server/mission/command_vocabulary.hpp"

#include <algorithm>
#include <cctype>
#include <stdexcept>

#include "sim/speech/spoken_number.hpp"

namespace plansim::mission {
namespace {

// Letters and digits apart, everything else a separator.
std::vector<std::string> raw_words(const std::string& text) {
    std::vector<std::string> out;
    std::string word;
    auto flush = [&] {
        if (!word.empty()) out.push_back(word);
        word.clear();
    };
    for (char c : text) {
        const auto u = static_cast<unsigned char>(c);
        if (!std::isalnum(u)) {
            flush();
            continue;
        }
        if (!word.empty() && std::isdigit(u) != std::isdigit(static_cast<unsigned char>(word.back())))
            flush();
        word += static_cast<char>(std::tolower(u));
    }
    flush();
    return out;
}

}  // namespace

std::string to_string(Verb verb) {
    switch (verb) {
        case Verb::notify: return "notify";
        case Verb::visit: return "visit";
        case Verb::go: return "go to";
    }
    return "?";
}

std::vector<std::string> name_words(const std::string& text) {
    std::vector<std::string> words = raw_words(text);
    std::vector<std::string> out;
    for (std::size_t i = 0; i < words.size(); ++i) {
        if (i + 1 < words.size())
            if (auto n = speech::parse_spoken_number(words[i] + " " + words[i + 1])) {
                out.push_back(std::to_string(*n));
                ++i;
                continue;
            }
        if (auto n = speech::parse_spoken_number(words[i]))
            out.push_back(std::to_string(*n));
        else
            out.push_back(words[i]);
    }
    return out;
}

const Place* CommandVocabulary::place(const std::string& waypoint) const {
    for (const Place& p : places)
        if (p.waypoint == waypoint) return &p;
    return nullptr;
}

std::vector<const Place*> CommandVocabulary::rooms() const {
    std::vector<const Place*> out;
    for (const Place& p : places)
        if (p.is_room) out.push_back(&p);
    return out;
}

std::string CommandVocabulary::goal(Verb verb, const std::string& waypoint) const {
    const GoalShape& s = shapes.at(verb);
    std::string out = "(" + s.predicate;
    for (std::size_t i = 0; i < s.args.size(); ++i) out += " " + (i == s.place_arg ? waypoint : s.args[i]);
    return out + ")";
}

std::string CommandVocabulary::room_numbers() const {
    std::vector<int> numbers;
    for (const Place& p : places)
        if (p.room_number) numbers.push_back(*p.room_number);
    std::sort(numbers.begin(), numbers.end());
    if (numbers.empty()) return "no numbered rooms";
    bool consecutive = true;
    for (std::size_t i = 1; i < numbers.size(); ++i)
        consecutive = consecutive && numbers[i] == numbers[i - 1] + 1;
    if (numbers.size() == 1) return "only room " + std::to_string(numbers[0]);
    if (consecutive && numbers.size() > 2)
        return "rooms " + std::to_string(numbers.front()) + "\u2013" + std::to_string(numbers.back());
    std::string out = "rooms ";
    for (std::size_t i = 0; i < numbers.size(); ++i)
        out += (i == 0 ? "" : i + 1 == numbers.size() ? " and " : ", ") + std::to_string(numbers[i]);
    return out;
}

std::string CommandVocabulary::place_names() const {
    std::string out;
    for (const Place& p : places) {
        if (!p.in_problem) continue;
        out += (out.empty() ? "" : ", ") + p.label;
    }
    return out;
}

}  // namespace plansim::mission
