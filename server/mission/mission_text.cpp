#include "server/mission/mission_text.hpp"

#include <algorithm>
#include <cctype>
#include <optional>
#include <set>

#include "server/mission/goal_order.hpp"
#include "sim/speech/spoken_number.hpp"

namespace plansim::mission {
namespace {

// ---- Words -----------------------------------------------------------------

struct Token {
    std::string word;           // lower case; "," "." ";" for punctuation; digits for a number
    std::optional<int> number;  // "15", "fifteen", "twenty-five"
    std::size_t begin = 0, end = 0;
};

bool is_stop(const std::string& w) { return w == "." || w == ";" || w == "!" || w == "?"; }

std::vector<Token> raw_tokens(const std::string& text) {
    std::vector<Token> out;
    std::size_t i = 0;
    while (i < text.size()) {
        const auto c = static_cast<unsigned char>(text[i]);
        if (std::isalpha(c) || std::isdigit(c)) {
            const bool digits = std::isdigit(c);
            std::size_t j = i;
            while (j < text.size() &&
                   (digits ? std::isdigit(static_cast<unsigned char>(text[j]))
                           : std::isalpha(static_cast<unsigned char>(text[j])) || text[j] == '\''))
                ++j;
            std::string w;
            for (std::size_t k = i; k < j; ++k)
                w += static_cast<char>(std::tolower(static_cast<unsigned char>(text[k])));
            if (w.size() > 2 && w.substr(w.size() - 2) == "'s") w.resize(w.size() - 2);  // "kenny's"
            out.push_back({w, std::nullopt, i, j});
            i = j;
        } else if (c == ',' || c == '.' || c == ';' || c == '!' || c == '?' || c == ':') {
            out.push_back({std::string(1, static_cast<char>(c)), std::nullopt, i, i + 1});
            ++i;
        } else {
            ++i;  // spaces, hyphens, quotes: separators
        }
    }
    return out;
}

// Digits and number words become one number token: "twenty five" -> 25.
std::vector<Token> tokens_of(const std::string& text) {
    std::vector<Token> raw = raw_tokens(text), out;
    for (std::size_t i = 0; i < raw.size(); ++i) {
        Token t = raw[i];
        if (std::isdigit(static_cast<unsigned char>(t.word[0]))) {
            t.number = t.word.size() > 6 ? 1000000 : std::stoi(t.word);
        } else if (i + 1 < raw.size()) {
            if (auto n = speech::parse_spoken_number(t.word + " " + raw[i + 1].word); n && *n % 10 != 0) {
                t = {std::to_string(*n), n, t.begin, raw[i + 1].end};
                ++i;
            }
        }
        if (!t.number)
            if (auto n = speech::parse_spoken_number(t.word)) t.number = n;
        if (t.number) t.word = std::to_string(*t.number);
        out.push_back(t);
    }
    return out;
}

std::size_t edit_distance(const std::string& a, const std::string& b) {
    std::vector<std::size_t> row(b.size() + 1);
    for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
    for (std::size_t i = 1; i <= a.size(); ++i) {
        std::size_t diagonal = row[0];
        row[0] = i;
        for (std::size_t j = 1; j <= b.size(); ++j) {
            const std::size_t up = row[j];
            row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
            diagonal = up;
        }
    }
    return row[b.size()];
}

std::string joined(const std::vector<std::string>& words) {
    std::string out;
    for (const auto& w : words) out += (out.empty() ? "" : " ") + w;
    return out;
}

// ---- The words the reader knows ---------------------------------------------

using Words = std::vector<std::string>;

struct VerbWords {
    Words words;
    Verb verb;
};

// Longest first within a verb, so "go back to" wins over "go to".
const std::vector<VerbWords>& verb_table() {
    static const std::vector<VerbWords> table = {
        {{"remind"}, Verb::notify},
        {{"reminding"}, Verb::notify},
        {{"tell"}, Verb::notify},
        {{"telling"}, Verb::notify},
        {{"notify"}, Verb::notify},
        {{"notifying"}, Verb::notify},
        {{"inform"}, Verb::notify},
        {{"informing"}, Verb::notify},
        {{"warn"}, Verb::notify},
        {{"warning"}, Verb::notify},
        {{"alert"}, Verb::notify},
        {{"alerting"}, Verb::notify},
        {{"announce", "to"}, Verb::notify},
        {{"speak", "to"}, Verb::notify},
        {{"talk", "to"}, Verb::notify},
        {{"check", "on"}, Verb::visit},
        {{"checking", "on"}, Verb::visit},
        {{"check"}, Verb::visit},
        {{"checking"}, Verb::visit},
        {{"visit"}, Verb::visit},
        {{"visiting"}, Verb::visit},
        {{"inspect"}, Verb::visit},
        {{"inspecting"}, Verb::visit},
        {{"stop", "by"}, Verb::visit},
        {{"stopping", "by"}, Verb::visit},
        {{"stop", "at"}, Verb::visit},
        {{"pass", "by"}, Verb::visit},
        {{"passing", "by"}, Verb::visit},
        {{"drop", "by"}, Verb::visit},
        {{"go", "back", "to"}, Verb::go},
        {{"going", "back", "to"}, Verb::go},
        {{"go", "to"}, Verb::go},
        {{"going", "to"}, Verb::go},
        {{"head", "back", "to"}, Verb::go},
        {{"head", "to"}, Verb::go},
        {{"heading", "to"}, Verb::go},
        {{"drive", "back", "to"}, Verb::go},
        {{"drive", "to"}, Verb::go},
        {{"driving", "to"}, Verb::go},
        {{"return", "to"}, Verb::go},
        {{"returning", "to"}, Verb::go},
        {{"move", "to"}, Verb::go},
        {{"moving", "to"}, Verb::go},
        {{"navigate", "to"}, Verb::go},
        {{"travel", "to"}, Verb::go},
        {{"come", "back", "to"}, Verb::go},
        {{"get", "back", "to"}, Verb::go},
        {{"end", "at"}, Verb::go},
        {{"end", "up", "at"}, Verb::go},
        {{"finish", "at"}, Verb::go},
        {{"park", "at"}, Verb::go},
    };
    return table;
}

// Words before a clause that ask nothing: "Kenny, please could you ...".
const std::set<std::string> courtesy = {
    "first", "finally", "lastly", "please", "kenny", "robot", "can",  "could", "would", "will", "you",
    "i",     "want",    "need",   "like",   "to",    "now",   "also", "then",  "go",    "and",  ","};
// What starts a message: "that the exam ends ...", "there are ...".
const std::set<std::string> message_cues = {":",    "that",   "there", "the",  "they", "their", "it",   "its",
                                            "your", "saying", "with",  "only", "just", "exam",  "exams"};
const std::set<std::string> minute_words = {"minute", "minutes", "min", "mins"};
const std::set<std::string> ordering_words = {"then", "next", "afterwards", "finally", "lastly", "later"};

// ---- Parsed clauses -----------------------------------------------------------

enum class Rank { plain, first, last };

struct Target {
    const Place* place;
    Rank rank = Rank::plain;
};

struct Clause {
    std::optional<Verb> verb;
    std::vector<Target> targets;
    std::vector<const Place*> excluded;
    bool rest = false;      // "the others": the rooms no other clause names
    bool in_order = false;  // "in that order": the targets one after another
    std::optional<int> minutes;
    bool carried = false;            // no verb of its own: "..., then room 2"
    std::optional<Verb> used;        // the verb its goals were made with (go may become visit)
    std::size_t begin = 0, end = 0;  // its words in the text
};

class Reader {
public:
    Reader(const std::string& text, const CommandVocabulary& v) : text_(text), v_(v), t_(tokens_of(text)) {}

    UnderstoodMission read();

private:
    // Cursor
    bool done(std::size_t k = 0) const { return i_ + k >= t_.size(); }
    const std::string& word(std::size_t k = 0) const {
        static const std::string none;
        return done(k) ? none : t_[i_ + k].word;
    }
    bool is(const Words& words, std::size_t k = 0) const {
        for (std::size_t j = 0; j < words.size(); ++j)
            if (word(k + j) != words[j]) return false;
        return true;
    }
    bool take(const Words& words) {
        if (!is(words)) return false;
        i_ += words.size();
        return true;
    }
    std::string phrase(std::size_t from, std::size_t to) const {  // tokens [from, to)
        if (from >= t_.size() || to <= from) return "";
        return text_.substr(t_[from].begin, t_[std::min(to, t_.size()) - 1].end - t_[from].begin);
    }
    [[noreturn]] void fail_here(const std::string& message, std::size_t words = 1) const {
        throw TextError(phrase(i_, i_ + words), message);
    }

    // Grammar
    void sentence();
    std::size_t clause(std::optional<Verb> carried = std::nullopt);
    std::optional<Verb> verb(std::size_t k = 0, std::size_t* length = nullptr) const;
    bool starts_clause(std::size_t k = 0) const;
    bool target_ahead(std::size_t k = 0) const;
    bool minutes_at(std::size_t k) const;
    void targets(Clause& c);
    void target_list(Clause& c, std::vector<Target>& into);
    bool target(Clause& c, std::vector<const Place*>& into);
    bool every_room(std::vector<const Place*>& into);
    bool rest_of_rooms(Clause& c);
    bool room_numbers(std::vector<const Place*>& into);
    const Place* place_name();
    [[noreturn]] void unknown_place() const;
    void message(Clause& c);
    void refuse_timed();
    bool at_boundary(std::size_t k = 0) const;

    // Building
    void resolve_verbs();
    std::vector<std::string> goals_of(std::size_t c, std::vector<std::string>* summaries = nullptr);
    void order_within(std::size_t c, UnderstoodMission& out);
    void add_edges(const std::vector<std::string>& before, const std::vector<std::string>& after,
                   UnderstoodMission& out) const;
    void check_acyclic(const UnderstoodMission& out) const;

    const std::string& text_;
    const CommandVocabulary& v_;
    std::vector<Token> t_;
    std::size_t i_ = 0;
    std::vector<Clause> clauses_;
    std::vector<std::vector<std::size_t>> segments_;          // "then" separates them
    std::vector<std::pair<std::size_t, std::size_t>> after_;  // clause a before clause b
};

UnderstoodMission Reader::read() {
    while (!done()) {
        if (is_stop(word())) {
            ++i_;
            continue;
        }
        sentence();
    }
    if (clauses_.empty())
        throw TextError(text_, "no command: say what the robot should do (remind, visit, go to)");
    resolve_verbs();
    UnderstoodMission out;
    std::vector<std::vector<std::string>> per_clause(clauses_.size());
    std::set<std::string> seen;
    for (std::size_t s = 0; s < segments_.size(); ++s)
        for (std::size_t c : segments_[s]) {
            per_clause[c] = goals_of(c, &out.summary);
            for (const auto& g : per_clause[c])
                if (seen.insert(g).second) out.goals.push_back(g);
            order_within(c, out);
        }
    for (std::size_t s = 0; s + 1 < segments_.size(); ++s) {
        std::vector<std::string> before, after;
        for (std::size_t c : segments_[s])
            before.insert(before.end(), per_clause[c].begin(), per_clause[c].end());
        for (std::size_t c : segments_[s + 1])
            after.insert(after.end(), per_clause[c].begin(), per_clause[c].end());
        add_edges(before, after, out);
    }
    for (auto [a, b] : after_) add_edges(per_clause[a], per_clause[b], out);
    for (std::size_t c = 0; c < clauses_.size(); ++c)
        if (clauses_[c].minutes && clauses_[c].verb == Verb::notify)
            for (const Target& t : clauses_[c].targets) {
                auto [it, fresh] = out.minutes.emplace(t.place->waypoint, *clauses_[c].minutes);
                if (!fresh && it->second != *clauses_[c].minutes)
                    throw TextError(phrase(0, t_.size()), t.place->label + " is told two different times (" +
                                                              std::to_string(it->second) + " and " +
                                                              std::to_string(*clauses_[c].minutes) +
                                                              " minutes)");
            }
    check_acyclic(out);
    return out;
}

// sentence := clause (link clause)*; a link is "and", ",", "then", "before", "after".
void Reader::sentence() {
    std::size_t first = i_;
    while (!done() && courtesy.count(word()) && !starts_clause()) ++i_;
    const bool ordered = first < i_ && std::any_of(t_.begin() + first, t_.begin() + i_, [](const Token& t) {
                             return ordering_words.count(t.word) > 0;
                         });
    if (segments_.empty() || ordered) segments_.emplace_back();
    // "After visiting room 1, notify room 3": the leading clause comes first.
    std::optional<bool> lead_after;
    if (take({"after"}))
        lead_after = true;
    else if (take({"before"}))
        lead_after = false;
    if (lead_after) take({","});
    std::size_t current = clause();
    if (lead_after) {
        take({","});
        while (!done() && courtesy.count(word()) && !starts_clause()) ++i_;
        const std::size_t main = clause();
        after_.emplace_back(*lead_after ? current : main, *lead_after ? main : current);
        current = main;
    }
    while (!done() && !is_stop(word())) {
        const std::size_t link = i_;
        bool then = false;
        while (!done() &&
               (word() == "," || word() == "and" || ordering_words.count(word()) || is({"after", "that"}))) {
            if (ordering_words.count(word())) then = true;
            if (take({"after", "that"})) {
                then = true;
                continue;
            }
            ++i_;
        }
        if (take({"before"})) {
            segments_.emplace_back();
            current = clause(clauses_[current].verb);
            continue;
        }
        if (take({"after"})) {
            const std::size_t earlier = clause(clauses_[current].verb);
            // The earlier clause sits in the current segment: "then" after it still follows both.
            after_.emplace_back(earlier, current);
            continue;
        }
        if (i_ == link)
            fail_here("not understood here: a new command starts with a verb (remind, visit, go to)");
        if (then) segments_.emplace_back();
        current = clause(clauses_[current].verb);
    }
}

std::optional<Verb> Reader::verb(std::size_t k, std::size_t* length) const {
    std::optional<Verb> best;
    std::size_t best_length = 0;
    for (const VerbWords& v : verb_table())
        if (v.words.size() > best_length && is(v.words, k)) {
            best = v.verb;
            best_length = v.words.size();
        }
    if (length) *length = best_length;
    return best;
}

bool Reader::starts_clause(std::size_t k) const { return verb(k).has_value(); }

// clause := verb targets [message] | targets (the verb carried from the clause before)
std::size_t Reader::clause(std::optional<Verb> carried) {
    Clause c;
    c.begin = i_;
    std::size_t length = 0;
    if (auto v = verb(0, &length)) {
        c.verb = v;
        i_ += length;
    } else if (done() || is_stop(word())) {
        throw TextError(phrase(c.begin > 0 ? c.begin - 1 : 0, c.begin),
                        "the sentence ends before saying what to do");
    } else if (!carried && !target_ahead()) {
        fail_here("not a command I know: start with remind, tell, notify, visit, check on or go to");
    } else {
        c.verb = carried;
        c.carried = carried.has_value();
    }
    targets(c);
    if (c.verb == Verb::notify) message(c);
    refuse_timed();
    if (!at_boundary()) fail_here("not understood here");
    c.end = i_;
    clauses_.push_back(c);
    segments_.back().push_back(clauses_.size() - 1);
    return clauses_.size() - 1;
}

// A number followed by "minutes" is a time, never a room.
bool Reader::minutes_at(std::size_t k) const {
    return !done(k) && t_[i_ + k].number && minute_words.count(word(k + 1)) > 0;
}

bool Reader::target_ahead(std::size_t k) const {
    while (word(k) == "the") ++k;
    if (done(k)) return false;
    static const std::set<std::string> starts = {"every",    "each",      "all",    "rooms",     "room",
                                                 "others",   "rest",      "other",  "remaining", "students",
                                                 "everyone", "everybody", "people", "exam"};
    const std::string& w = word(k);
    if (w == "exam") return word(k + 1) == "room" || word(k + 1) == "rooms";
    if (starts.count(w)) return true;
    for (const Place& p : v_.places)
        for (const auto& name : p.names)
            if (!name.empty() && name.front() == w) return true;
    return false;
}

void Reader::targets(Clause& c) {
    target_list(c, c.targets);
    static const std::vector<Words> except = {{"except", "for"}, {"except"},        {"but", "not"},
                                              {"but"},           {"other", "than"}, {"apart", "from"},
                                              {"excluding"},     {"without"}};
    for (const Words& w : except)
        if (take(w)) {
            std::vector<Target> left_out;
            target_list(c, left_out);
            for (const Target& t : left_out) c.excluded.push_back(t.place);
            break;
        }
    static const std::vector<Words> in_order = {{"in", "that", "order"},   {"in", "this", "order"},
                                                {"in", "order"},           {"in", "sequence"},
                                                {"1", "after", "another"}, {"1", "after", "the", "other"}};
    for (const Words& w : in_order)
        if (take(w)) c.in_order = true;
}

// target (("," | "and" | "as well as" | "plus") target)* with "first"/"last" after any of them.
void Reader::target_list(Clause& c, std::vector<Target>& into) {
    while (true) {
        std::vector<const Place*> named;
        if (!target(c, named)) {
            if (named.empty() && into.empty() && !c.rest) unknown_place();
            break;
        }
        Rank rank = Rank::plain;
        if (take({"first"}))
            rank = Rank::first;
        else if (take({"last"}) || take({"lastly"}))
            rank = Rank::last;
        take({"too"}) || take({"as", "well"});
        for (const Place* p : named) {
            auto it = std::find_if(into.begin(), into.end(), [&](const Target& t) { return t.place == p; });
            if (it == into.end())
                into.push_back({p, rank});
            else if (rank != Rank::plain)
                it->rank = rank;
        }
        const std::size_t save = i_;
        bool alternative = false;
        while (word() == "," || word() == "and" || word() == "plus" || word() == "or" ||
               is({"as", "well", "as"})) {
            alternative = alternative || word() == "or";
            i_ += is({"as", "well", "as"}) ? 3 : 1;
        }
        // A spoken list has no commas: "visit rooms one three and five".
        if (!target_ahead() || starts_clause()) {
            i_ = save;
            break;
        }
        if (alternative) {
            const std::size_t at = i_;
            std::vector<const Place*> other;
            target(c, other);
            std::string first, second;
            for (const Place* p : named) first += (first.empty() ? "" : ", ") + p->label;
            for (const Place* p : other) second += (second.empty() ? "" : ", ") + p->label;
            throw TextError(phrase(save, at), "two readings: say which one", {},
                            {(c.verb ? to_string(*c.verb) + " " : "") + first,
                             (c.verb ? to_string(*c.verb) + " " : "") + second});
        }
    }
}

bool Reader::target(Clause& c, std::vector<const Place*>& into) {
    const std::size_t start = i_;
    take({"the"});
    static const std::vector<Words> people = {{"students"}, {"everyone"}, {"everybody"}, {"people"}};
    for (const Words& w : people)
        if (take(w)) {
            take({"in"}) || take({"of"}) || take({"at"});
            take({"the"});
            break;
        }
    if (rest_of_rooms(c) || every_room(into) || room_numbers(into)) return true;
    if (const Place* p = place_name()) {
        into.push_back(p);
        return true;
    }
    if (i_ != start && (word() == "room" || word() == "rooms" || done() || !target_ahead())) unknown_place();
    i_ = start;
    return false;
}

// "every room", "each exam room", "all rooms", "all of the five rooms".
bool Reader::every_room(std::vector<const Place*>& into) {
    const std::size_t start = i_;
    if (!(take({"every"}) || take({"each"}) || take({"all"}))) return false;
    take({"of"});
    take({"the"});
    std::optional<int> count;
    std::size_t count_at = i_;
    if (!done() && t_[i_].number) count = t_[i_++].number;
    take({"exam"});
    if (!(take({"room"}) || take({"rooms"}))) {
        i_ = start;
        return false;
    }
    const std::vector<const Place*> rooms = v_.rooms();
    if (rooms.empty()) throw TextError(phrase(start, i_), "the " + v_.world + " world has no rooms");
    if (count && *count != static_cast<int>(rooms.size()))
        throw TextError(phrase(count_at, count_at + 1),
                        "the " + v_.world + " world has " + std::to_string(rooms.size()) + " rooms");
    into.insert(into.end(), rooms.begin(), rooms.end());
    return true;
}

// "the others", "the rest", "the other rooms", "all the other rooms".
bool Reader::rest_of_rooms(Clause& c) {
    static const std::vector<Words> rest = {{"all", "the", "other", "rooms"},
                                            {"all", "other", "rooms"},
                                            {"the", "other", "rooms"},
                                            {"other", "rooms"},
                                            {"the", "others"},
                                            {"others"},
                                            {"the", "rest", "of", "the", "rooms"},
                                            {"the", "rest"},
                                            {"rest"},
                                            {"the", "remaining", "rooms"},
                                            {"remaining", "rooms"}};
    for (const Words& w : rest)
        if (take(w)) {
            if (v_.rooms().empty()) throw TextError(joined(w), "the " + v_.world + " world has no rooms");
            c.rest = true;
            return true;
        }
    return false;
}

// "room 3", "rooms 1, 3 and 5", "exam rooms two and four".
bool Reader::room_numbers(std::vector<const Place*>& into) {
    const std::size_t start = i_;
    take({"exam"});
    if (!(word() == "room" || word() == "rooms") || done(1) || !t_[i_ + 1].number || minutes_at(1)) {
        i_ = start;
        return false;
    }
    ++i_;
    while (!done() && t_[i_].number && !minutes_at(0)) {
        const int n = *t_[i_].number;
        const Place* found = nullptr;
        for (const Place& p : v_.places)
            if (p.room_number == n) found = found ? found : &p;
        if (!found) {
            std::string nearest;
            int best = 1 << 30;
            for (const Place& p : v_.places)
                if (p.room_number && std::abs(*p.room_number - n) < best) {
                    best = std::abs(*p.room_number - n);
                    nearest = "room " + std::to_string(*p.room_number);
                }
            throw TextError("room " + phrase(i_, i_ + 1),
                            "the " + v_.world + " world has " + v_.room_numbers(), nearest);
        }
        // "Rooms three and three" is a slip or a mishearing of two rooms:
        // reading it as one would drop the other.
        if (std::find(into.begin(), into.end(), found) != into.end())
            throw TextError(phrase(start, i_ + 1), found->label + " is named twice: name each room once");
        into.push_back(found);
        ++i_;
        const std::size_t save = i_;
        while (word() == "," || word() == "and") ++i_;
        if (done() || !t_[i_].number || minutes_at(0)) {
            i_ = save;
            break;
        }
    }
    return true;
}

// The longest name of a place at the cursor; two places under one name is ambiguous.
const Place* Reader::place_name() {
    std::size_t best = 0;
    std::vector<const Place*> found;
    for (const Place& p : v_.places)
        for (const auto& name : p.names) {
            if (name.size() < best || !is(name)) continue;
            if (name.size() > best) found.clear();
            best = name.size();
            if (std::find(found.begin(), found.end(), &p) == found.end()) found.push_back(&p);
        }
    if (found.empty()) return nullptr;
    if (found.size() > 1) {
        std::vector<std::string> readings;
        for (const Place* p : found) readings.push_back(p->label + " (" + p->waypoint + ")");
        throw TextError(phrase(i_, i_ + best), "names more than one place", {}, readings);
    }
    i_ += best;
    return found.front();
}

void Reader::unknown_place() const {
    if (word() == "room" || word() == "rooms")
        throw TextError(phrase(i_, i_ + 1), "which one? the " + v_.world + " world has " + v_.room_numbers());
    if (done() || is_stop(word()))
        throw TextError(phrase(i_ > 0 ? i_ - 1 : 0, i_), "the sentence ends before naming a place");
    // The nearest name to the next word or two, if it is near.
    std::string suggestion;
    std::size_t best = 3, words = 1;
    for (const Place& p : v_.places)
        for (const auto& name : p.names)
            for (std::size_t n = 1; n <= 2 && !done(n - 1); ++n) {
                std::string heard;
                for (std::size_t j = 0; j < n; ++j) heard += (j ? " " : "") + word(j);
                const std::size_t d = edit_distance(heard, joined(name));
                if (d < best && d * 3 <= heard.size()) {
                    best = d;
                    suggestion = p.label;
                    words = n;
                }
            }
    throw TextError(
        phrase(i_, i_ + words),
        "the " + v_.world + " world has no place of that name (its places: " + v_.place_names() + ")",
        suggestion);
}

// message := words up to the end of the clause, saying once "N minutes".
void Reader::message(Clause& c) {
    if (at_boundary()) return;
    const std::size_t start = i_;
    const bool cued = message_cues.count(word()) || minutes_at(0);
    if (!cued && !(word() == "in" && minutes_at(1))) return;  // refuse_timed or the clause says what is wrong
    if (!cued && (at_boundary(3))) {
        const std::string n = phrase(i_ + 1, i_ + 2);
        throw TextError(phrase(start, start + 3),
                        "two readings: say \"that the exam ends in " + n +
                            " minutes\" for the message, or leave the time out",
                        {},
                        {"notify now, saying the exam ends in " + n + " minutes",
                         "notify " + n + " minutes from now (a goal at a time: not supported)"});
    }
    while (!at_boundary()) {
        if (t_[i_].number) {
            if (!minutes_at(0)) fail_here("a number in the message that is not a number of minutes");
            if (c.minutes) fail_here("the message says two times", 2);
            const int n = *t_[i_].number;
            if (n < 1 || n > speech::max_spoken_number)
                fail_here(
                    "the message can say 1 to " + std::to_string(speech::max_spoken_number) + " minutes", 2);
            c.minutes = n;
        }
        ++i_;
    }
    if (!c.minutes)
        throw TextError(phrase(start, i_),
                        "the robot's message can only say how many minutes remain: say "
                        "\"that the exam ends in N minutes\"");
}

// "check on room 5 in 20 minutes": a goal at a time or by a deadline.
void Reader::refuse_timed() {
    static const std::set<std::string> when = {"in", "within", "by", "at", "before", "after"};
    if (!when.count(word())) return;
    std::size_t k = 1;
    while (word(k) == "the" || word(k) == "minute" || word(k) == "next") ++k;
    if (done(k) || !t_[i_ + k].number) return;
    if (!minute_words.count(word(k + 1)) && word(k + 1) != "seconds" && word(k + 1) != "hours") return;
    throw TextError(phrase(i_, i_ + k + 2),
                    "a goal at a time or by a deadline is not supported: the " + v_.world +
                        " domain has no clock a plan can wait for or race against; leave the time out");
}

bool Reader::at_boundary(std::size_t k) const {
    if (done(k) || is_stop(word(k)) || word(k) == "," || ordering_words.count(word(k))) return true;
    if (word(k) == "and")
        return starts_clause(k + 1) || ordering_words.count(word(k + 1)) || word(k + 1) == "," ||
               (word(k + 1) == "after" && word(k + 2) == "that") || target_ahead(k + 1);
    // "visit room 1 then room 2 after that go to the dock"
    if (word(k) == "after" && word(k + 1) == "that") return true;
    if (word(k) == "before" || word(k) == "after") return starts_clause(k + 1) || target_ahead(k + 1);
    return false;
}

// ---- Building the goals ---------------------------------------------------------

// A clause without a verb of its own takes the one before it, or for a leading
// "After room 1, visit room 3", the one after it; its minutes come along.
void Reader::resolve_verbs() {
    for (std::size_t c = 0; c < clauses_.size(); ++c) {
        Clause& clause = clauses_[c];
        if (clause.verb) {
            if (clause.carried && !clause.minutes && c > 0 && clauses_[c - 1].verb == clause.verb)
                clause.minutes = clauses_[c - 1].minutes;
            continue;
        }
        for (std::size_t d = c + 1; d < clauses_.size() && !clause.verb; ++d) clause.verb = clauses_[d].verb;
        if (!clause.verb)
            throw TextError(phrase(clause.begin, clause.end),
                            "no verb: say what to do there (remind, visit, go to)");
    }
}

std::vector<std::string> Reader::goals_of(std::size_t index, std::vector<std::string>* summaries) {
    Clause& c = clauses_[index];
    if (c.rest) {
        std::set<const Place*> named;
        for (std::size_t d = 0; d < clauses_.size(); ++d)
            if (d != index)
                for (const Target& t : clauses_[d].targets) named.insert(t.place);
        for (const Place* p : v_.rooms())
            if (!named.count(p) && std::none_of(c.targets.begin(), c.targets.end(),
                                                [&](const Target& t) { return t.place == p; }))
                c.targets.push_back({p, Rank::plain});
    }
    for (const Place* p : c.excluded) {
        auto it =
            std::find_if(c.targets.begin(), c.targets.end(), [&](const Target& t) { return t.place == p; });
        if (it == c.targets.end())
            throw TextError(p->label,
                            "is not one of the places to leave out of \"" + phrase(c.begin, c.end) + "\"");
        c.targets.erase(it);
    }
    if (c.targets.empty()) throw TextError(phrase(c.begin, c.end), "leaves nothing to do");
    Verb verb = *c.verb;
    const bool last_segment =
        std::find(segments_.back().begin(), segments_.back().end(), index) != segments_.back().end();
    const bool before_another =
        std::any_of(after_.begin(), after_.end(), [&](auto e) { return e.first == index; });
    if (verb == Verb::go && (!last_segment || before_another) && v_.shapes.count(Verb::visit))
        verb = Verb::visit;  // "go to the lobby, then ...": the robot passes by; only the last "go" is where
                             // it ends
    if (verb == Verb::go && c.targets.size() > 1)
        throw TextError(phrase(c.begin, c.end),
                        "the robot can end up in one place only: say \"visit\" for several");
    if (!v_.shapes.count(verb))
        throw TextError(phrase(c.begin, c.end), "the " + v_.world + " domain has no action that can " +
                                                    to_string(verb) + " a waypoint");
    c.used = verb;
    std::vector<std::string> out;
    for (const Target& t : c.targets) {
        if (!t.place->in_problem)
            throw TextError(t.place->label,
                            "the mission's PDDL problem has no waypoint " + t.place->waypoint +
                                ", so no plan can reach it (its places: " + v_.place_names() + ")");
        out.push_back(v_.goal(verb, t.place->waypoint));
        if (summaries)
            summaries->push_back(
                to_string(verb) + " " + t.place->label +
                (verb == Verb::notify
                     ? " (" + std::to_string(c.minutes.value_or(v_.default_minutes)) + " minutes)"
                     : ""));
    }
    return out;
}

void Reader::order_within(std::size_t index, UnderstoodMission& out) {
    const Clause& c = clauses_[index];
    auto goal = [&](const Target& t) { return v_.goal(*c.used, t.place->waypoint); };
    for (const Target& a : c.targets)
        for (const Target& b : c.targets)
            if (&a != &b && ((a.rank == Rank::first && b.rank != Rank::first) ||
                             (a.rank != Rank::last && b.rank == Rank::last)))
                add_edges({goal(a)}, {goal(b)}, out);
    if (c.in_order)
        for (std::size_t k = 0; k + 1 < c.targets.size(); ++k)
            add_edges({goal(c.targets[k])}, {goal(c.targets[k + 1])}, out);
}

void Reader::add_edges(const std::vector<std::string>& before, const std::vector<std::string>& after,
                       UnderstoodMission& out) const {
    for (const auto& a : before)
        for (const auto& b : after) {
            const std::pair<std::string, std::string> edge{a, b};
            if (a != b && std::find(out.order.begin(), out.order.end(), edge) == out.order.end())
                out.order.push_back(edge);
        }
}

void Reader::check_acyclic(const UnderstoodMission& out) const {
    if (const auto cycle = order_cycle(out.order))
        throw TextError(phrase(0, t_.size()), "the order contradicts itself: " + cycle->second +
                                                  " must come both before and after " + cycle->first);
}

}  // namespace

TextError::TextError(std::string phrase, const std::string& message, std::string suggestion,
                     std::vector<std::string> readings)
    : std::runtime_error("\"" + phrase + "\": " + message +
                         (suggestion.empty() ? "" : " (did you mean \"" + suggestion + "\"?)")),
      phrase_(std::move(phrase)),
      suggestion_(std::move(suggestion)),
      readings_(std::move(readings)) {}

UnderstoodMission understand_text(const std::string& text, const CommandVocabulary& vocabulary) {
    return Reader(text, vocabulary).read();
}

}  // namespace plansim::mission
