#include "server/mission/command_listener.hpp"

#include <algorithm>
#include <vector>

#include "server/mission/mission_text.hpp"
#include "sim/speech/message.hpp"
#include "sim/speech/spoken_number.hpp"

namespace plansim::mission {
namespace {

struct NumberSlot {
    std::size_t begin, end;  // words [begin, end)
    int value;
};

std::vector<NumberSlot> numbers_in(const std::vector<std::string>& words) {
    std::vector<NumberSlot> out;
    for (std::size_t i = 0; i < words.size(); ++i) {
        if (i + 1 < words.size())
            if (auto n = speech::parse_spoken_number(words[i] + " " + words[i + 1])) {
                out.push_back({i, i + 2, *n});
                ++i;
                continue;
            }
        if (auto n = speech::parse_spoken_number(words[i])) out.push_back({i, i + 1, *n});
    }
    return out;
}

std::string joined(const std::vector<std::string>& words, std::size_t begin, std::size_t end) {
    std::string out;
    for (std::size_t i = begin; i < end; ++i) out += (out.empty() ? "" : " ") + words[i];
    return out;
}

}  // namespace

CommandListener::CommandListener(const CommandVocabulary& vocabulary, speech::RecognizerOptions options)
    : vocabulary_(vocabulary),
      dictionary_(options.dictionary),
      grammar_(command_grammar(vocabulary, options.dictionary)),
      recognizer_(grammar_.jsgf, grammar_.words, std::move(options)) {}

HeardCommand CommandListener::hear(const speech::Audio& audio) {
    const speech::Transcript best = recognizer_.recognize(audio);
    HeardCommand out{best.text, std::nullopt, best.decode_ms};
    if (best.text.empty())
        throw TextError("", "nothing was heard that is a command: speak it again, or type it");
    const std::vector<std::string> words = speech::words_of(best.text);
    // The best reading that says none of the numbers heard: under a grammar
    // of the same shape, so its score compares with the reading heard.
    for (const NumberSlot& slot : numbers_in(words)) {
        Without other;
        const bool minutes = slot.end < words.size() && words[slot.end].rfind("minute", 0) == 0;
        (minutes ? other.minutes : other.rooms).insert(slot.value);
        const CommandGrammar without = command_grammar(vocabulary_, dictionary_, other);
        const speech::Transcript rival = recognizer_.recognize(audio, without.jsgf);
        out.decode_ms += rival.decode_ms;
        if (rival.text.empty()) continue;  // nothing else fits the audio at all
        const int margin = best.score - rival.score;
        out.weakest_margin = std::min(out.weakest_margin.value_or(margin), margin);
        if (margin < min_margin)
            throw TextError(joined(words, slot.begin, slot.end),
                            "heard, but not surely: say it again, or type it", {}, {best.text, rival.text});
    }
    return out;
}

}  // namespace plansim::mission
