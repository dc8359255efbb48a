#include "server/mission/command_listener.hpp"

#include <chrono>
#include <future>
#include <map>
#include <vector>

#include "server/mission/mission_text.hpp"
#include "sim/speech/message.hpp"
#include "sim/speech/room_acoustics.hpp"
#include "sim/speech/spoken_number.hpp"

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

// Numbers, and the words only one place's names have.
std::set<std::string> deciding_words(const CommandVocabulary& vocabulary) {
    std::set<std::string> out;
    for (int n = 1; n <= speech::max_spoken_number; ++n)
        for (std::string& w : speech::words_of(speech::spoken_number(n))) out.insert(std::move(w));
    std::map<std::string, int> places_with;
    for (const Place& place : vocabulary.places) {
        std::set<std::string> words;
        for (const std::vector<std::string>& name : place.names) words.insert(name.begin(), name.end());
        for (const std::string& w : words) ++places_with[w];
    }
    for (const auto& [word, places] : places_with)
        if (places == 1) out.insert(word);
    return out;
}

}  // namespace

CommandListener::CommandListener(const CommandVocabulary& vocabulary, speech::RecognizerOptions options)
    : vocabulary_(vocabulary),
      grammar_(command_grammar(vocabulary, options.dictionary)),
      deciding_words_(deciding_words(vocabulary)) {
    // Wider than pocketsphinx's defaults: under a grammar this strict, 10 dB
    // of noise pruned the only path through some commands, and nothing was
    // heard (8 of 120 test hearings, all at 10 dB); it costs about 40 % more
    // decoding time.
    options.beam = 1e-70;
    options.word_beam = 1e-50;
    // Twice pocketsphinx's default: at 4 of 128 a codebook, noise moved the
    // acoustic scores enough to refuse 3 more of 120 test hearings, at 4-10 %
    // more decoding time (docs/mission-text.md, "Spoken").
    options.gaussians = 8;
    for (std::size_t i = 0; i < warps.size(); ++i) {
        options.frequency_warp = warps[i];
        recognizers_[i] = std::make_unique<speech::Recognizer>(grammar_.jsgf, grammar_.words, options);
    }
}

HeardCommand CommandListener::hear(const speech::Audio& recording) {
    const auto start = std::chrono::steady_clock::now();
    const speech::Audio audio =
        speech::raise_noise_floor(recording, kQuietestNoise_dB, recording.samples.size());
    std::vector<std::future<speech::Transcript>> others;
    for (std::size_t i = 1; i < warps.size(); ++i)
        others.push_back(
            std::async(std::launch::async, [&, i] { return recognizers_[i]->recognize(audio); }));
    std::vector<speech::Transcript> readings = {recognizers_[0]->recognize(audio)};
    for (auto& f : others) readings.push_back(f.get());

    HeardCommand out;
    for (const speech::Transcript& r : readings) {
        if (r.text.empty()) continue;
        if (out.text.empty()) out.text = r.text;
        if (!same_mission(out.text, r.text, vocabulary_))
            throw TextError(differing_words(out.text, r.text), "heard two ways: say it again, or type it", {},
                            {out.text, r.text});
        ++out.hearings;
    }
    if (out.text.empty())
        throw TextError("", "nothing was heard that is a command: speak it again, or type it");
    for (const speech::Transcript& r : readings) require_deciding_words_said(r);
    out.decode_ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    return out;
}

void CommandListener::require_deciding_words_said(const speech::Transcript& heard) const {
    for (const speech::WordTiming& w : heard.words)
        if (deciding_words_.count(w.word) && w.end_s - w.start_s < w.phones * kShortestPhone_s)
            throw TextError(w.word, "heard too briefly to be sure it was said: say it again, or type it");
}

}  // namespace plansim::mission
