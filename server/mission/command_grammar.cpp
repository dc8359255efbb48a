#include "server/mission/command_grammar.hpp"

#include <algorithm>
#include <cctype>
#include <functional>
#include <optional>
#include <set>
#include <stdexcept>
#include <utility>

#include "sim/speech/message.hpp"
#include "sim/speech/recognizer.hpp"
#include "sim/speech/spoken_number.hpp"

namespace plansim::mission {
namespace {

// A name's words as they are said: digits spelled out.
std::string spoken(const std::vector<std::string>& words) {
    std::string out;
    for (const std::string& w : words) {
        const bool number = std::isdigit(static_cast<unsigned char>(w[0]));
        const int n = number ? std::stoi(w) : 0;
        if (number && (n < 1 || n > speech::max_spoken_number)) return "";
        out += (out.empty() ? "" : " ") + (number ? speech::spoken_number(n) : w);
    }
    return out;
}

std::string alternatives(const std::vector<std::string>& options) {
    std::string out;
    for (const std::string& o : options) out += (out.empty() ? "" : " | ") + o;
    return out;
}

class Builder {
public:
    explicit Builder(const std::function<bool(const std::string&)>& known) : known_(known) {}

    // Keeps the phrases whose every word the dictionary has.
    std::vector<std::string> keep(const std::vector<std::string>& phrases) {
        std::vector<std::string> out;
        for (const std::string& p : phrases)
            if (!p.empty() && all_known(p)) {
                out.push_back(p);
                add_words(p);
            }
        return out;
    }
    std::vector<std::string> words() const { return {words_.begin(), words_.end()}; }

private:
    bool all_known(const std::string& phrase) const {
        for (const std::string& w : split(phrase))
            if (w.front() != '<' && w != "[" && w != "]" && w != "(" && w != ")" && w != "|" && !known_(w))
                return false;
        return true;
    }
    void add_words(const std::string& phrase) {
        for (const std::string& w : split(phrase))
            if (std::isalpha(static_cast<unsigned char>(w.front()))) words_.insert(w);
    }
    static std::vector<std::string> split(const std::string& s) {
        std::vector<std::string> out;
        std::string w;
        for (char c : s + " ") {
            if (c == ' ') {
                if (!w.empty()) out.push_back(w);
                w.clear();
            } else {
                w += c;
            }
        }
        return out;
    }

    const std::function<bool(const std::string&)>& known_;
    std::set<std::string> words_;
};

// The places as they are said: a numbered room by its number, others with
// an optional "the" ("the lobby").
std::vector<std::string> place_phrases(const CommandVocabulary& v) {
    std::vector<std::string> out;
    std::set<std::string> seen;
    for (const Place& p : v.places) {
        if (!p.in_problem) continue;
        for (const auto& name : p.names) {
            const std::string s = spoken(name);
            const bool numbered = std::isdigit(static_cast<unsigned char>(name.back()[0]));
            if (!s.empty() && seen.insert(s).second) out.push_back(numbered ? s : "[ the ] " + s);
        }
    }
    return out;
}

// Deliberately narrow: each extra freedom is a wrong command the recogniser
// can hear in noise. Lists have "and" before their last item, a command has
// at most three clauses, and "every room" takes one exception list or one
// room first or last.
CommandGrammar build(const CommandVocabulary& v, const std::function<bool(const std::string&)>& known) {
    Builder b(known);
    std::vector<std::string> room_numbers, numbers;  // numbers: of minutes, plural
    for (const Place& p : v.places)
        if (p.in_problem && p.room_number && *p.room_number >= 1 &&
            *p.room_number <= speech::max_spoken_number)
            room_numbers.push_back(speech::spoken_number(*p.room_number));
    for (int n = 2; n <= speech::max_spoken_number; ++n) numbers.push_back(speech::spoken_number(n));
    const std::vector<std::string> places = b.keep(place_phrases(v));
    if (places.empty())
        throw std::invalid_argument("world " + v.world + ": no place has a name that can be spoken");
    room_numbers = b.keep(room_numbers);
    numbers = b.keep(numbers);
    b.keep({"and"});

    std::string g = "#JSGF V1.0;\ngrammar mission_command;\n";
    g += "public <command> = [<courtesy>] <clause> [<next>] [<next>];\n";
    g += "<courtesy> = " + alternatives(b.keep({"please", "kenny", "kenny please"})) + ";\n";
    g += "<next> = <link> <clause> | " + alternatives(b.keep({"then <place>"})) + ";\n";
    g += "<link> = " + alternatives(b.keep({"and", "then", "and then", "after that", "and finally"})) + ";\n";
    std::vector<std::string> clauses;
    if (v.shapes.count(Verb::notify)) {
        g += "<notify> = (" + alternatives(b.keep({"remind", "tell", "notify", "inform", "warn"})) +
             ") <targets> [<message>];\n";
        // Verb and noun agree with the number: "there are one minute left"
        // is a reading noise makes of "twelve minutes", never a sentence.
        g += "<message> = " +
             alternatives(
                 b.keep({"that the exam ends in <minutes>", "[ that ] there are <number> minutes left",
                         "[ that ] there is one minute left", "that <number> minutes remain",
                         "that one minute remains"})) +
             ";\n";
        g += "<minutes> = " + alternatives(b.keep({"<number> minutes", "one minute"})) + ";\n";
        g += "<number> = " + alternatives(numbers) + ";\n";
        clauses.push_back("<notify>");
    }
    if (v.shapes.count(Verb::visit)) {
        g += "<visit> = (" + alternatives(b.keep({"visit", "check on", "inspect"})) + ") <targets> [" +
             alternatives(b.keep({"in that order"})) + "];\n";
        clauses.push_back("<visit>");
    }
    if (v.shapes.count(Verb::go)) {
        g += "<go> = (" + alternatives(b.keep({"go to", "go back to", "return to", "drive to", "head to"})) +
             ") <place>;\n";
        clauses.push_back("<go>");
    }
    if (clauses.empty())
        throw std::invalid_argument("world " + v.world + ": its domain has no verb a command can use");
    g += "<clause> = " + alternatives(clauses) + ";\n";
    std::vector<std::string> targets = {"<list>"};
    if (!v.rooms().empty())
        for (const std::string& all : b.keep({"every room", "all rooms", "all the rooms"}))
            targets.push_back(all + " [" +
                              alternatives(b.keep({"except <list>", "<place> first", "<place> last"})) + "]");
    g += "<targets> = " + alternatives(targets) + ";\n";
    std::vector<std::string> lists = {"<place>", "<place> and <place>", "<place> <place> and <place>"};
    if (!room_numbers.empty())
        for (const std::string& l : b.keep({"rooms <room_number> and <room_number>",
                                            "rooms <room_number> <room_number> and <room_number>"}))
            lists.push_back(l);
    g += "<list> = " + alternatives(lists) + ";\n";
    g += "<place> = " + alternatives(places) + ";\n";
    if (!room_numbers.empty()) g += "<room_number> = " + alternatives(room_numbers) + ";\n";
    return {g, b.words()};
}

// Where a number's words and those that agree with it lie: [begin, end).
std::pair<std::size_t, std::size_t> agreeing_span(const std::vector<std::string>& words,
                                                  const SpokenNumber& number) {
    std::size_t begin = number.begin, end = number.end;
    if (!number.of_minutes) return {begin, end};
    ++end;  // "minute" or "minutes"
    if (begin > 0 && (words[begin - 1] == "is" || words[begin - 1] == "are")) --begin;
    if (end < words.size() && (words[end] == "remain" || words[end] == "remains")) ++end;
    return {begin, end};
}

// Whether `n` is `heard` with a word added: "fifty three" for "fifty". A
// word that short is what noise can hold at little cost (the duration check,
// command_listener.hpp); as a rival it fits nearly as well as the number
// heard, said or not.
bool extends(int heard, int n) { return heard >= 20 && heard % 10 == 0 && n > heard && n < heard + 10; }

// Whether one is the other's -teen or -ty twin ("fifteen", "fifty"). Said,
// either fits within 100 of the other: the stress that tells them apart is
// nothing the model scores. The -teen check judges them by the /n/
// (command_listener.hpp).
bool twins(int a, int b) { return speech::teen_twin(a) == b || speech::teen_twin(b) == a; }

// The span said with `n` minutes, agreeing as the heard one did.
std::string minutes_said(std::size_t begin, std::size_t end, const SpokenNumber& number, int n) {
    const bool one = n == 1;
    std::string out = begin < number.begin ? (one ? "is " : "are ") : "";
    out += speech::spoken_number(n) + (one ? " minute" : " minutes");
    if (end > number.end + 1) out += one ? " remains" : " remain";
    return out;
}

}  // namespace

std::vector<SpokenNumber> numbers_in(const std::vector<std::string>& words) {
    std::vector<SpokenNumber> out;
    for (std::size_t i = 0; i < words.size(); ++i) {
        std::size_t end = i + 1;
        std::optional<int> n;
        if (i + 1 < words.size()) n = speech::parse_spoken_number(words[i] + " " + words[i + 1]);
        if (n)
            end = i + 2;
        else
            n = speech::parse_spoken_number(words[i]);
        if (!n) continue;
        out.push_back({i, end, *n, end < words.size() && words[end].starts_with("minute")});
        i = end - 1;
    }
    return out;
}

// `words` with `number` left out of the spoken list of rooms it is in
// ("rooms three two and four" without "two": "rooms three and four"); none
// when it is in no such list of two or more.
std::optional<std::string> list_without(const std::vector<std::string>& words, const SpokenNumber& number) {
    if (number.of_minutes) return std::nullopt;
    const std::vector<SpokenNumber> all = numbers_in(words);
    auto at =
        std::find_if(all.begin(), all.end(), [&](const SpokenNumber& n) { return n.begin == number.begin; });
    if (at == all.end()) return std::nullopt;
    // The list's numbers follow one another, "and" before the last.
    const auto follows = [&](const SpokenNumber& a, const SpokenNumber& b) {
        return !b.of_minutes && (b.begin == a.end || (b.begin == a.end + 1 && words[a.end] == "and"));
    };
    auto first = at, last = at;
    while (first != all.begin() && follows(*(first - 1), *first)) --first;
    while (last + 1 != all.end() && follows(*last, *(last + 1))) ++last;
    if (first == last || first->begin == 0 || words[first->begin - 1] != "rooms") return std::nullopt;
    std::vector<std::string> kept;
    for (auto n = first; n <= last; ++n)
        if (n != at) kept.push_back(speech::joined(words, n->begin, n->end));
    std::string list = kept.size() == 1 ? "room " + kept[0] : "rooms";
    for (std::size_t k = 0; kept.size() > 1 && k < kept.size(); ++k)
        list += (k + 1 == kept.size() ? " and " : " ") + kept[k];
    std::string out;
    for (std::size_t i = 0; i + 1 < first->begin; ++i) out += words[i] + " ";
    out += list;
    for (std::size_t i = last->end; i < words.size(); ++i) out += " " + words[i];
    return out;
}

std::string other_number_grammar(const CommandVocabulary& v, const CommandGrammar& grammar,
                                 const std::vector<std::string>& words, const SpokenNumber& number) {
    const std::set<std::string> words_had(grammar.words.begin(), grammar.words.end());
    const std::function<bool(const std::string&)> known = [&](const std::string& w) {
        return words_had.count(w) > 0;
    };
    Builder b(known);
    const auto [begin, end] = agreeing_span(words, number);
    std::vector<std::string> others;
    if (number.of_minutes) {
        for (int n = 1; n <= speech::max_spoken_number; ++n)
            if (n != number.value && !extends(number.value, n) && !twins(number.value, n))
                others.push_back(minutes_said(begin, end, number, n));
    } else {
        std::set<int> rooms;
        for (const Place& p : v.places)
            if (p.in_problem && p.room_number && *p.room_number != number.value && *p.room_number >= 1 &&
                *p.room_number <= speech::max_spoken_number)
                rooms.insert(*p.room_number);
        for (const int n : rooms) others.push_back(speech::spoken_number(n));
    }
    others = b.keep(others);
    // Noise can make a room's number of nothing; said, the number fits
    // better than its list without it.
    std::optional<std::string> without = list_without(words, number);
    if (without && b.keep({*without}).empty()) without.reset();
    if (others.empty() && !without) return "";
    std::string rule;
    if (!others.empty()) {
        for (std::size_t i = 0; i < begin; ++i) rule += " " + words[i];
        rule += " ( " + alternatives(others) + " )";
        for (std::size_t i = end; i < words.size(); ++i) rule += " " + words[i];
    }
    if (without) rule += (rule.empty() ? " " : " | ") + *without;
    return "#JSGF V1.0;\ngrammar other_number;\npublic <reading> =" + rule + ";\n";
}

// Built twice: once to learn which words it would use, once with those the
// dictionary has.
CommandGrammar command_grammar(const CommandVocabulary& v, const std::filesystem::path& dictionary) {
    std::set<std::string> asked;
    build(v, [&](const std::string& w) { return asked.insert(w), true; });
    const std::set<std::string> known = speech::dictionary_words(dictionary, {asked.begin(), asked.end()});
    return build(v, [&](const std::string& w) { return known.count(w) > 0; });
}

}  // namespace plansim::mission
