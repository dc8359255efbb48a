// Missions said aloud: commands synthesised by espeak-ng in three voices,
// played into a room at 10 and 20 dB SNR, heard by pocketsphinx with the
// campus's command grammar at three vocal tract warps, and read as text. A
// heard command must give the same mission as the typed one, or be refused:
// never a different room or number than was said.
#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <random>
#include <sstream>

#include "planning/pddl/model.hpp"
#include "server/mission/command_grammar.hpp"
#include "server/mission/command_listener.hpp"
#include "server/mission/command_vocabulary.hpp"
#include "server/mission/mission_text.hpp"
#include "server/mission/world.hpp"
#include "server/mission/world_vocabulary.hpp"
#include "sim/speech/message.hpp"
#include "sim/speech/recognizer.hpp"
#include "sim/speech/resampler.hpp"
#include "sim/speech/room_acoustics.hpp"
#include "sim/speech/synthesizer.hpp"

namespace plansim::mission {
namespace {

CommandVocabulary campus() {
    const WorldModel world = load_world(std::filesystem::path(PLANSIM_SOURCE_DIR) / "assets/worlds/campus");
    const pddl::Model model = pddl::load_model_files(world.domain->string(), world.problem->string());
    return make_vocabulary(world, model.domain, model.problem);
}

const std::vector<std::string> commands = {
    "remind rooms one three and five that the exam ends in fifteen minutes",
    "tell exam room two that there are ten minutes left then go back to the dock",
    "visit every room except room four",
    "notify all rooms room three first",
    "go to the lobby",
    "check on room five",
    "visit room one then room two then room three",
    "inform room four that twenty five minutes remain",
    "notify room two and then return to the dock",
    "visit rooms two and four in that order",
    // Written after the warps were chosen on the ten above, and kept apart in
    // the figures (docs/mission-text.md); the wider beams and the number
    // agreement in the grammar came from their failures.
    "please go to the dock",
    "warn room three that five minutes remain",
    "inspect rooms one and five",
    "visit every room except room two",
    "notify all rooms room one last",
    "kenny please tell room five there are thirty minutes left",
    "head to the lobby then return to the dock",
    "remind exam room one that the exam ends in forty minutes",
    "check on rooms three and four in that order",
    "tell every room that there are twelve minutes left and then go to the dock",
};

// One voice at 10 and 20 dB, each in two draws of the room's noise: how many
// commands gave the typed mission. A heard command that gives another mission
// fails the test at once.
int heard_as_typed(const std::string& voice) {
    const CommandVocabulary v = campus();
    CommandListener listener(v);
    const speech::Resampler to_16k(22050, speech::Recognizer::sample_rate);
    const speech::Synthesizer synthesizer({voice, 175});
    int same = 0;
    // The second draw came after the warps, the beams and the number
    // agreement were chosen; in it all three warps heard "rooms two five and
    // four" for "rooms two and four" (command_listener.hpp).
    for (const std::uint64_t draw : {7, 1007})
        for (const double snr : {10.0, 20.0})
            for (std::size_t i = 0; i < commands.size(); ++i) {
                const UnderstoodMission typed = understand_text(commands[i], v);
                const speech::Audio room = speech::RoomAcoustics{}.play(
                    to_16k(synthesizer.synthesize(commands[i])), {snr}, draw + i);
                try {
                    const HeardCommand heard = listener.hear(room);
                    const UnderstoodMission m = understand_text(heard.text, v);
                    const bool as_typed =
                        m.goals == typed.goals && m.minutes == typed.minutes && m.order == typed.order;
                    EXPECT_TRUE(as_typed) << voice << " at " << snr << " dB (draw " << draw << "): said \""
                                          << commands[i] << "\", heard \"" << heard.text << "\"";
                    same += as_typed;
                } catch (const TextError& e) {
                    // Heard two ways: the words they differ in, and both readings.
                    if (!e.readings().empty()) {
                        EXPECT_EQ(e.readings().size(), 2u);
                        EXPECT_FALSE(e.phrase().empty()) << e.what();
                    }
                    std::cout << voice << " at " << snr << " dB (draw " << draw << "): said \"" << commands[i]
                              << "\", refused: " << e.what() << "\n";
                }
            }
    std::cout << voice << ": " << same << " of " << 4 * commands.size()
              << " spoken commands gave the typed mission\n";
    return same;
}

// The issue asks 95 % over the three voices. The bar below is a little under
// what each voice reaches (docs/mission-text.md), so that a regression shows.
constexpr int kAtLeast = 70;  // of 80 per voice

TEST(SpokenCommand, AmericanVoiceHeardAsTypedOrRefused) { EXPECT_GE(heard_as_typed("en-us"), kAtLeast); }
TEST(SpokenCommand, BritishVoiceHeardAsTypedOrRefused) { EXPECT_GE(heard_as_typed("en-gb-x-rp"), kAtLeast); }
TEST(SpokenCommand, DeeperVoiceHeardAsTypedOrRefused) { EXPECT_GE(heard_as_typed("en-us+m3"), kAtLeast); }

std::string reminder(const std::string& minutes) {
    return "remind room one that the exam ends in " + minutes + " minutes";
}

std::string time_left(const std::string& minutes) {
    return "tell room one that there are " + minutes + " minutes left";
}

// A command said into the room: by whom, how loud over its noise, and the
// noise's draw.
struct Said {
    std::string sentence;
    std::uint64_t seed = 0;
    double snr = 10.0;
    std::string voice = "en-us";
};

// What the listener heard; thrown when it refuses.
HeardCommand heard_by(CommandListener& listener, const Said& said) {
    const speech::Resampler to_16k(22050, speech::Recognizer::sample_rate);
    const speech::Synthesizer voice({said.voice, 175});
    return listener.hear(
        speech::RoomAcoustics{}.play(to_16k(voice.synthesize(said.sentence)), {said.snr}, said.seed));
}

std::string hear(CommandListener& listener, const Said& said) { return heard_by(listener, said).text; }

// Refused, naming the word every warp heard and saying why.
void expect_refused(CommandListener& listener, const Said& said, const std::string& heard,
                    const std::string& why) {
    try {
        ADD_FAILURE() << said.voice << " said \"" << said.sentence << "\", heard \"" << hear(listener, said)
                      << "\"";
    } catch (const TextError& e) {
        EXPECT_EQ(e.phrase(), heard) << e.what();
        EXPECT_NE(std::string(e.what()).find(why), std::string::npos) << e.what();
    }
}

// Heard as said; what the listener heard.
HeardCommand expect_heard(CommandListener& listener, const Said& said) {
    const HeardCommand heard = heard_by(listener, said);
    EXPECT_EQ(heard.text, said.sentence) << said.voice << " at " << said.snr << " dB";
    return heard;
}

// All three warps hear this "sixty" as "fifty" (before the check, the
// mission reminded of 50 minutes); above 4 kHz its /s/ stands where an /f/
// cannot, so it is refused. Heard as said, "sixty" and "fifty" stand.
TEST(SpokenCommand, AnSHeardAsAnFIsRefusedByItsHiss) {
    CommandListener listener(campus());
    expect_refused(listener, {reminder("sixty"), 160}, "fifty", "hiss");
    expect_heard(listener, {reminder("sixty"), 560, 20.0});
    expect_heard(listener, {reminder("fifty"), 550});
}

// All three warps hear this "fifteen" as "fifty" (before the check, a
// 50-minute reminder); aligned phone by phone, the /m/ of "minutes" holds its
// /n/ as well, so it is refused with the number it may have been.
TEST(SpokenCommand, ATeenHeardAsItsTyIsRefusedByTheNasalLeftOver) {
    CommandListener listener(campus());
    expect_refused(listener, {reminder("fifteen"), 115}, "fifty", "may have been \"fifteen\"");
    expect_heard(listener, {reminder("thirty"), 130});
}

// All three warps hear this "ninety" as "twenty" and this "nine" as "five"
// (before the check, 20 and 5 minutes); the voice hums through their /n/
// where a /t/ or an /f/ is silent, so they are refused. Said, "twenty" and
// "five" stand, as does "room two", whose /t/ is silent only inside the /m/.
TEST(SpokenCommand, ANasalHeardAsAVoicelessSoundIsRefusedByItsHum) {
    CommandListener listener(campus());
    expect_refused(listener, {time_left("ninety"), 2190, 20.0, "en-gb-x-rp"}, "twenty",
                   "humming where its /t/");
    expect_refused(listener, {time_left("nine"), 2109}, "five", "humming where its /f/");
    expect_heard(listener, {time_left("twenty"), 2120, 20.0, "en-gb-x-rp"});
    expect_heard(listener, {time_left("five"), 2105});
    expect_heard(listener, {"visit room one then room two then room three", 1013, 10.0, "en-gb-x-rp"});
}

std::string remaining(const std::string& minutes) {
    return "warn room three that " + minutes + " minutes remain";
}

// After "that" all three warps hear these "ninety" and "nine" as "twenty"
// and "five" (before the check, 20 and 5 minutes): the /t/ of "that" is
// silent, but no longer than a /t/ alone, so they are refused. Said, "five"
// stands, here with the /t/'s release sounding for a frame in the silence.
TEST(SpokenCommand, AfterAVoicelessSoundOnlyALongerSilenceShowsAVoicelessOnset) {
    CommandListener listener(campus());
    expect_refused(listener, {remaining("ninety"), 5390, 20.0, "en-gb-x-rp"}, "twenty",
                   "humming where its /t/");
    expect_refused(listener, {remaining("nine"), 5309}, "five", "humming where its /f/");
    expect_heard(listener, {remaining("five"), 5705, 20.0});
    expect_heard(listener, {remaining("twenty"), 5320, 20.0, "en-gb-x-rp"});
}

// All three warps hear en-gb-x-rp's "there are nine minutes left" as "one
// minute remains" (before the check, a 1-minute message): the grammar's
// number agreement takes the noun and verb along. The plural's /s/ still
// hisses where the "minute" heard ends, so it is refused. Said, "one minute"
// stands before "left" and "remains".
TEST(SpokenCommand, OneMinuteHeardWhereMinutesHissesIsRefused) {
    CommandListener listener(campus());
    expect_refused(listener, {time_left("nine"), 509, 10.0, "en-gb-x-rp"}, "one minute",
                   "hiss like the 's' of \"minutes\"");
    expect_heard(listener, {"tell room one that there is one minute left", 501, 10.0, "en-gb-x-rp"});
    expect_heard(listener, {"warn room three that one minute remains", 501, 10.0, "en-gb-x-rp"});
}

// All three warps hear en-gb-x-rp's "ends in twelve minutes" as "ends in
// one minute" (before the check, a 1-minute reminder); the voice falls
// silent for the /t/ where a "one" would hum from its /w/ on, so it is
// refused. Said, "one minute" stands.
TEST(SpokenCommand, AVoicedSoundHeardWhereTheVoiceStopsIsRefused) {
    CommandListener listener(campus());
    expect_refused(listener, {reminder("twelve"), 112, 10.0, "en-gb-x-rp"}, "one",
                   "silent where its /w/ hums");
    expect_heard(listener, {"remind room one that the exam ends in one minute", 101, 10.0, "en-gb-x-rp"});
}

// All three warps hear en-gb-x-rp's "there are twelve minutes left" as "two
// minutes" (before the check, a 2-minute message): aligned phone by phone,
// the /uw/ of that "two" holds the /w eh l v/ of "twelve" as well, so it is
// refused. Said, "two" stands, as does the command's last word, said slower.
TEST(SpokenCommand, APhoneHeldAsLongAsSeveralIsRefused) {
    CommandListener listener(campus());
    expect_refused(listener, {time_left("twelve"), 1712, 20.0, "en-gb-x-rp"}, "two", "held its /uw/");
    expect_refused(listener, {time_left("twelve"), 2912, 20.0, "en-gb-x-rp"}, "two", "held its /uw/");
    expect_heard(listener, {time_left("two"), 1702, 20.0, "en-gb-x-rp"});
    expect_heard(listener, {"visit every room except room two", 20, 10.0});
}

// All three warps hear these "ends in nine minutes" as "ends in one minute"
// (before the check, a 1-minute reminder): the /n/ of "nine" runs into the
// /n/ of "in", which then holds two, so they are refused. Said, "one minute"
// stands.
TEST(SpokenCommand, AVoicedWordAfterAnNHeldForTwoIsRefused) {
    CommandListener listener(campus());
    expect_refused(listener, {reminder("nine"), 8509, 10.0, "en-gb-x-rp"}, "one",
                   "may have begun with an /n/");
    expect_refused(listener, {reminder("nine"), 10509, 10.0, "en-us+m3"}, "one",
                   "may have begun with an /n/");
    expect_heard(listener, {"remind room one that the exam ends in one minute", 9701, 10.0, "en-us+m3"});
}

// All three warps hear "ends in nine minutes" here as "ends in one minute",
// and the checks before pass it: the /n/ of "in" is held for less than two.
// For en-gb-x-rp "five minutes" fits the recording nearly as well as the
// "one minute" heard; for en-us+m3, "nine minutes" does at the shorter vocal
// tract, and fits better there. A said "one" fits several hundred better
// than any other number at every warp. Refused.
TEST(SpokenCommand, ANumberAnotherFitsNearlyAsWellIsRefused) {
    CommandListener listener(campus());
    expect_refused(listener, {reminder("nine"), 1709, 10.0, "en-gb-x-rp"}, "one",
                   "fits the sound nearly as well");
    expect_refused(listener, {reminder("nine"), 14109, 10.0, "en-us+m3"}, "one",
                   "\"nine minutes\" fits the sound as well or better");
    expect_heard(listener, {"remind room one that the exam ends in one minute", 1701, 10.0, "en-gb-x-rp"});
}

// Where the warps hear two missions, the one two of them heard stands when
// every warp's judge finds it fitting the sound better than the other by
// kVoteMargin. Here the longer vocal tract heard "remind exam room one then
// visit room one and inform the lobby". Two searches that heard "visit room one and
// room two" (for "then room two") are not outvoted, since every judge finds
// that fitting better; nor is "rooms three two and four" when the judges
// find it fitting better than "rooms three and four" by less than the bound.
TEST(SpokenCommand, TwoWarpsOutvoteTheThirdOnlyWhereEveryJudgeAgrees) {
    CommandListener listener(campus());
    const HeardCommand heard =
        expect_heard(listener, {"remind exam room one that the exam ends in forty minutes", 5024});
    ASSERT_TRUE(heard.vote_margin.has_value());
    EXPECT_GE(*heard.vote_margin, CommandListener::kVoteMargin);
    expect_refused(listener, {"visit room one then room two then room three", 5013, 20.0, "en-us+m3"}, "and",
                   "heard two ways");
    expect_refused(listener, {"check on rooms three and four in that order", 7025, 20.0, "en-gb-x-rp"}, "two",
                   "heard two ways");
    // Heard one way, there is no vote to weigh.
    EXPECT_FALSE(heard_by(listener, {"go to the lobby", 7011}).vote_margin.has_value());
}

// Where the judges do not outvote the dissent, and it departs from the two
// in deciding words alone, a check that refuses one of those words refutes
// it. The shorter vocal tract heard "rooms two five and four", a "five"
// squeezed under the least a word takes: every judge sides with the two
// warps, but by 29. The longer heard "forty" for "fourteen", its /n/ run
// into "minutes". A dissent that departs further is not refuted, for the
// two can be wrong with it: the longer tract's "remind dock then room one
// after that visit rooms three four and three" names room 3 twice, and the
// command is refused; so is one whose dissent the checks pass, where the
// two heard "then visit room one and inform the lobby" for "that the exam
// ends in forty minutes" and the shorter tract heard it as said.
TEST(SpokenCommand, ADissentTheChecksRefuteIsNoRival) {
    CommandListener listener(campus());
    const HeardCommand squeezed = expect_heard(listener, {"visit rooms two and four in that order", 8016});
    ASSERT_TRUE(squeezed.refuted.has_value());
    EXPECT_EQ(squeezed.refuted->reading, "visit rooms two five and four in that order");
    EXPECT_NE(squeezed.refuted->because.find("\"five\": heard too briefly"), std::string::npos);
    ASSERT_TRUE(squeezed.vote_margin.has_value());
    EXPECT_LT(*squeezed.vote_margin, CommandListener::kVoteMargin);
    const HeardCommand teen = expect_heard(listener, {reminder("fourteen"), 16514, 20.0});
    ASSERT_TRUE(teen.refuted.has_value());
    EXPECT_NE(teen.refuted->because.find("may have been \"fourteen\""), std::string::npos);

    const std::string forty = "remind exam room one that the exam ends in forty minutes";
    expect_refused(listener, {forty, 6024}, "exam room one that the exam ends in forty minutes",
                   "heard two ways");
    expect_refused(listener, {forty, 8024}, "then visit room one and inform the lobby", "heard two ways");
}

// The rival to a number: the reading as it is but for that number, any
// other in its place, minutes agreeing with their noun and verb.
TEST(SpokenCommand, AnotherNumberGrammarKeepsTheReadingButTheNumber) {
    const CommandVocabulary v = campus();
    const CommandGrammar grammar = command_grammar(v, speech::RecognizerOptions{}.dictionary);
    const std::vector<std::string> words = speech::words_of("tell room one there is one minute left");
    const std::vector<SpokenNumber> numbers = numbers_in(words);
    ASSERT_EQ(numbers.size(), 2u);
    EXPECT_FALSE(numbers[0].of_minutes);
    EXPECT_TRUE(numbers[1].of_minutes);
    const std::string rooms = other_number_grammar(v, grammar, words, numbers[0]);
    EXPECT_NE(rooms.find("tell room ( two | three | four | five ) there is one minute left;"),
              std::string::npos)
        << rooms;
    const std::string minutes = other_number_grammar(v, grammar, words, numbers[1]);
    EXPECT_NE(minutes.find("tell room one there ( are two minutes | are three minutes"), std::string::npos)
        << minutes;
    EXPECT_NE(minutes.find("| are ninety nine minutes ) left;"), std::string::npos) << minutes;
    EXPECT_EQ(minutes.find("is one minute"), std::string::npos) << minutes;

    const std::vector<std::string> remain =
        speech::words_of("warn room three that twenty five minutes remain");
    const std::string other = other_number_grammar(v, grammar, remain, numbers_in(remain)[1]);
    EXPECT_NE(other.find("that ( one minute remains | two minutes remain"), std::string::npos) << other;
    EXPECT_EQ(other.find("twenty five minutes"), std::string::npos) << other;

    const std::vector<std::string> fifty =
        speech::words_of("remind room one that the exam ends in fifty minutes");
    const std::string not_fifty = other_number_grammar(v, grammar, fifty, numbers_in(fifty)[1]);
    EXPECT_NE(not_fifty.find("| forty nine minutes | sixty minutes |"), std::string::npos) << not_fifty;
    EXPECT_EQ(not_fifty.find("fifty"), std::string::npos) << not_fifty;  // no "fifty three", no "fifteen"
    EXPECT_NE(not_fifty.find("| fourteen minutes | sixteen minutes |"), std::string::npos) << not_fifty;

    // A room's number in a list has its list without it as a rival too.
    const std::vector<std::string> three =
        speech::words_of("check on rooms three two and four in that order");
    const std::string not_two = other_number_grammar(v, grammar, three, numbers_in(three)[1]);
    EXPECT_NE(not_two.find("check on rooms three ( one | three | four | five ) and four in that order | "
                           "check on rooms three and four in that order;"),
              std::string::npos)
        << not_two;
    const std::vector<std::string> two = speech::words_of("visit rooms two and four then go to the dock");
    const std::string not_four = other_number_grammar(v, grammar, two, numbers_in(two)[1]);
    EXPECT_NE(not_four.find("| visit room two then go to the dock;"), std::string::npos) << not_four;
    const std::string not_one = other_number_grammar(v, grammar, fifty, numbers_in(fifty)[0]);
    EXPECT_EQ(not_one.find("| remind"), std::string::npos) << "room one is in no list: " << not_one;
}

// A random sentence of a JSGF grammar as command_grammar() writes it: rules
// "<name> = body;", a body of words, <rules>, ( groups ), [ options ] and |.
class GrammarSampler {
public:
    explicit GrammarSampler(const std::string& jsgf) {
        std::istringstream in(jsgf);
        for (std::string line; std::getline(in, line);) {
            const std::size_t eq = line.find(" = ");
            if (eq == std::string::npos) continue;
            std::string name = line.substr(0, eq);
            if (name.starts_with("public ")) name = name.substr(7);
            const std::vector<std::string> tokens = tokens_of(line.substr(eq + 3, line.rfind(';') - eq - 3));
            std::size_t at = 0;
            rules_[name] = alternatives(tokens, at);
        }
    }

    std::string sentence(const std::string& rule, std::mt19937& rng) const {
        std::string out;
        say(rules_.at(rule), rng, out);
        return out;
    }

private:
    struct Node {
        enum Kind { word, rule, sequence, choice, optional } kind;
        std::string text;
        std::vector<Node> parts;
    };

    static std::vector<std::string> tokens_of(const std::string& body) {
        std::vector<std::string> out;
        std::string token;
        for (const char c : body + " ") {
            const bool mark = c == '(' || c == ')' || c == '[' || c == ']' || c == '|';
            if (c == ' ' || mark) {
                if (!token.empty()) out.push_back(token);
                token.clear();
                if (mark) out.emplace_back(1, c);
            } else {
                token += c;
            }
        }
        return out;
    }
    static bool ends_sequence(const std::string& t) { return t == "|" || t == ")" || t == "]"; }
    static Node alternatives(const std::vector<std::string>& tokens, std::size_t& at) {
        Node out{Node::choice, "", {sequence(tokens, at)}};
        while (at < tokens.size() && tokens[at] == "|") out.parts.push_back(sequence(tokens, ++at));
        return out;
    }
    static Node sequence(const std::vector<std::string>& tokens, std::size_t& at) {
        Node out{Node::sequence, "", {}};
        while (at < tokens.size() && !ends_sequence(tokens[at])) {
            const std::string& t = tokens[at++];
            if (t == "(" || t == "[") {
                Node inner = alternatives(tokens, at);
                ++at;  // the closing bracket
                out.parts.push_back(t == "(" ? inner : Node{Node::optional, "", {inner}});
            } else {
                out.parts.push_back({t.front() == '<' ? Node::rule : Node::word, t, {}});
            }
        }
        return out;
    }
    void say(const Node& n, std::mt19937& rng, std::string& out) const {
        switch (n.kind) {
            case Node::word: out += (out.empty() ? "" : " ") + n.text; break;
            case Node::rule: say(rules_.at(n.text), rng, out); break;
            case Node::sequence:
                for (const Node& part : n.parts) say(part, rng, out);
                break;
            case Node::choice:
                say(n.parts[std::uniform_int_distribution<std::size_t>(0, n.parts.size() - 1)(rng)], rng,
                    out);
                break;
            case Node::optional:
                if (rng() % 2) say(n.parts.front(), rng, out);
                break;
        }
    }

    std::map<std::string, Node> rules_;
};

// What the recogniser can hear is what the grammar makes: a sentence of it
// the text reader cannot read is a command no one can give by voice, and a
// reading that outvotes or ties the one said ("remind the dock then room one
// after that inform the lobby" was refused at "after"). The grammar does not
// know what its sentences mean: an order that contradicts itself, the dock
// left out of "every room", a room told two times or named twice in a list,
// the reader refuses for that.
TEST(SpokenCommand, EverySentenceOfTheGrammarReadsAsText) {
    const CommandVocabulary v = campus();
    const GrammarSampler grammar(command_grammar(v, speech::RecognizerOptions{}.dictionary).jsgf);
    const std::vector<const char*> meaning = {"the order contradicts itself",
                                              "is not one of the places to leave out",
                                              "is told two different times", "is named twice"};
    std::mt19937 rng(1);
    int unread = 0;
    for (int i = 0; i < 20000 && unread < 10; ++i) {
        const std::string sentence = grammar.sentence("<command>", rng);
        try {
            understand_text(sentence, v);
        } catch (const TextError& e) {
            const std::string why = e.what();
            if (std::any_of(meaning.begin(), meaning.end(),
                            [&](const char* m) { return why.find(m) != std::string::npos; }))
                continue;
            ADD_FAILURE() << "\"" << sentence << "\": " << why;
            ++unread;
        }
    }
}

TEST(SpokenCommand, GrammarLeavesOutWordsTheDictionaryLacks) {
    const CommandGrammar grammar = command_grammar(campus(), speech::RecognizerOptions{}.dictionary);
    EXPECT_EQ(grammar.jsgf.find(" wp "), std::string::npos);
    EXPECT_NE(grammar.jsgf.find("exam room three"), std::string::npos);
    EXPECT_NE(grammar.jsgf.find("lobby"), std::string::npos);
}

}  // namespace
}  // namespace plansim::mission
