#include "server/mission/command_listener.hpp"

#include <chrono>
#include <future>
#include <vector>

#include "server/mission/mission_text.hpp"
#include "sim/speech/message.hpp"

namespace plansim::mission {
namespace {

std::string joined(const std::vector<std::string>& words, std::size_t begin, std::size_t end) {
    std::string out;
    for (std::size_t i = begin; i < end; ++i) out += (out.empty() ? "" : " ") + words[i];
    return out;
}

// The words of `a` where it departs from `b`, or of `b` where `a` is all in
// it: what was heard two ways.
std::string differing_words(const std::string& a, const std::string& b) {
    const std::vector<std::string> x = speech::words_of(a), y = speech::words_of(b);
    std::size_t head = 0, tail = 0;
    while (head < x.size() && head < y.size() && x[head] == y[head]) ++head;
    while (tail < x.size() - head && tail < y.size() - head &&
           x[x.size() - 1 - tail] == y[y.size() - 1 - tail])
        ++tail;
    return head + tail < x.size() ? joined(x, head, x.size() - tail) : joined(y, head, y.size() - tail);
}

// Two readings give one mission when the goals, their order and the
// message's minutes are the same ("return to the dock", "go to the dock").
bool same_mission(const std::string& a, const std::string& b, const CommandVocabulary& vocabulary) {
    if (a == b) return true;
    try {
        const UnderstoodMission x = understand_text(a, vocabulary), y = understand_text(b, vocabulary);
        return x.goals == y.goals && x.order == y.order && x.minutes == y.minutes;
    } catch (const TextError&) {
        return false;  // a reading the text reader refuses is no mission to agree on
    }
}

}  // namespace

CommandListener::CommandListener(const CommandVocabulary& vocabulary, speech::RecognizerOptions options)
    : vocabulary_(vocabulary), grammar_(command_grammar(vocabulary, options.dictionary)) {
    // Wider than pocketsphinx's defaults: under a grammar this strict, 10 dB
    // of noise pruned the only path through some commands, and nothing was
    // heard (8 of 120 test hearings, all at 10 dB); it costs about 40 % more
    // decoding time.
    options.beam = 1e-70;
    options.word_beam = 1e-50;
    for (std::size_t i = 0; i < warps.size(); ++i) {
        options.frequency_warp = warps[i];
        recognizers_[i] = std::make_unique<speech::Recognizer>(grammar_.jsgf, grammar_.words, options);
    }
}

HeardCommand CommandListener::hear(const speech::Audio& audio) {
    const auto start = std::chrono::steady_clock::now();
    std::vector<std::future<speech::Transcript>> others;
    for (std::size_t i = 1; i < warps.size(); ++i)
        others.push_back(
            std::async(std::launch::async, [&, i] { return recognizers_[i]->recognize(audio); }));
    std::vector<std::string> readings = {recognizers_[0]->recognize(audio).text};
    for (auto& f : others) readings.push_back(f.get().text);

    HeardCommand out;
    for (const std::string& r : readings) {
        if (r.empty()) continue;
        if (out.text.empty()) out.text = r;
        if (!same_mission(out.text, r, vocabulary_))
            throw TextError(differing_words(out.text, r), "heard two ways: say it again, or type it", {},
                            {out.text, r});
        ++out.hearings;
    }
    if (out.text.empty())
        throw TextError("", "nothing was heard that is a command: speak it again, or type it");
    out.decode_ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    return out;
}

}  // namespace plansim::mission
