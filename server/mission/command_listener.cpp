#include "server/mission/command_listener.hpp"

#include <algorithm>
#include <cctype>
#include <chrono>
#include <future>
#include <map>
#include <optional>
#include <vector>

#include "server/mission/mission_text.hpp"
#include "sim/speech/message.hpp"
#include "sim/speech/room_acoustics.hpp"
#include "sim/speech/spoken_number.hpp"

namespace plansim::mission {
namespace {

// Where two readings depart from each other: the words of each between the
// head and the tail they share.
struct Departure {
    std::vector<std::string> a, b;
};

Departure departure(const std::string& a, const std::string& b) {
    const std::vector<std::string> x = speech::words_of(a), y = speech::words_of(b);
    std::size_t head = 0, tail = 0;
    while (head < x.size() && head < y.size() && x[head] == y[head]) ++head;
    while (tail < x.size() - head && tail < y.size() - head &&
           x[x.size() - 1 - tail] == y[y.size() - 1 - tail])
        ++tail;
    const auto span = [&](const std::vector<std::string>& w) {
        return std::vector<std::string>(w.begin() + static_cast<std::ptrdiff_t>(head),
                                        w.end() - static_cast<std::ptrdiff_t>(tail));
    };
    return {span(x), span(y)};
}

// The words of `a` where it departs from `b`, or of `b` where `a` is all in
// it: what was heard two ways.
std::string differing_words(const std::string& a, const std::string& b) {
    const Departure d = departure(a, b);
    const std::vector<std::string>& words = d.a.empty() ? d.b : d.a;
    return speech::joined(words, 0, words.size());
}

bool was_heard(const speech::Transcript& reading) { return !reading.text.empty(); }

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

// The phones of a reading, each a unit to align.
std::vector<speech::AlignmentUnit> phone_units(const speech::Transcript& reading) {
    std::vector<speech::AlignmentUnit> out;
    for (const speech::WordTiming& w : reading.words)
        for (const std::string& phone : w.phones) out.push_back({phone, true});
    return out;
}

// The words of a reading, each a unit to align (as a word, any of its
// pronunciations).
std::vector<speech::AlignmentUnit> word_units(const std::string& text) {
    std::vector<speech::AlignmentUnit> out;
    for (std::string& w : speech::words_of(text)) out.push_back({std::move(w), false});
    return out;
}

// The -teen number said with the same start as a -ty one: "fifteen" for
// "fifty"; none for the others ("twenty" has no twin).
std::optional<std::string> teen_twin(const std::string& word) {
    const std::optional<int> n = speech::parse_spoken_number(word);
    const std::optional<int> twin = n ? speech::teen_twin(*n) : std::nullopt;
    if (!twin) return std::nullopt;
    return speech::spoken_number(*twin);
}

bool is_nasal(const std::string& phone) { return phone == "M" || phone == "N" || phone == "NG"; }

std::string lower_case(std::string phone) {
    for (char& c : phone) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return phone;
}

// A word's first sound as the voicing checks judge it. The dictionary's
// second "one" begins with /hh/, which the recogniser picks where noise
// comes before the /w/: judged by the /w/.
const std::string& first_sound(const speech::WordTiming& w) {
    return w.phones.front() == "HH" && w.phones.size() > 1 ? w.phones[1] : w.phones.front();
}

// Whether the recording's high band has told the word at `at` from the
// rival's: one begins with a sibilant, the other with a weak fricative, and
// the heard one's onset passed the hiss check. The model's cepstra blur the
// two; a said "sixty" fit only 26 better than "fifty".
bool onsets_told_apart(const speech::Transcript& heard, const speech::Transcript& rival, std::size_t at) {
    if (at >= heard.words.size() || at >= rival.words.size() || heard.words[at].phones.empty() ||
        rival.words[at].phones.empty())
        return false;
    const std::string &h = heard.words[at].phones.front(), &r = rival.words[at].phones.front();
    return (speech::is_sibilant(h) && speech::is_weak_fricative(r)) ||
           (speech::is_weak_fricative(h) && speech::is_sibilant(r));
}

double duration(const speech::WordTiming& unit) { return unit.end_s - unit.start_s; }

// Where a word's first sound ends: its first kOnsetShare.
double onset_end(const speech::WordTiming& w) {
    return w.start_s + CommandListener::kOnsetShare * duration(w);
}

// Whether [start_s, end_s) hisses like an /s/ above 4 kHz: within
// kSibilantUnderSpeech_dB of the recording's vowels.
bool hisses(const speech::HighBand& band, double start_s, double end_s) {
    return band.peak_db(start_s, end_s) > band.speech_db() - CommandListener::kSibilantUnderSpeech_dB;
}

// The speaker's pace: the mean length of the aligned phones but the one at
// `except`.
double pace(const std::vector<speech::WordTiming>& phones, std::size_t except) {
    double total = 0.0;
    for (std::size_t i = 0; i < phones.size(); ++i)
        if (i != except) total += duration(phones[i]);
    return phones.size() > 1 ? total / static_cast<double>(phones.size() - 1) : 0.0;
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
    options.all_senones = true;
    for (std::size_t i = 0; i < warps.size(); ++i) {
        options.frequency_warp = warps[i];
        rival_judges_[i] = std::make_unique<speech::Recognizer>(grammar_.jsgf, grammar_.words, options);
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
    out.hearings = static_cast<int>(std::count_if(readings.begin(), readings.end(), was_heard));
    if (out.hearings == 0)
        throw TextError("", "nothing was heard that is a command: speak it again, or type it");
    const Bands bands{speech::HighBand(audio), speech::VoicingBand(audio)};
    const WarpVote vote = count_votes(audio, bands, readings);
    const speech::Transcript& heard = readings[vote.reading];
    out.text = heard.text;
    out.vote_margin = vote.margin;
    out.refuted = vote.refuted;
    // The other warps that heard this mission must have said its deciding
    // words too, each within its own reading.
    for (const speech::Transcript& r : readings)
        if (&r != &heard && was_heard(r) && same_mission(heard.text, r.text, vocabulary_)) {
            require_deciding_words_said(r);
            require_onsets_heard(r, bands.high);
        }
    require_sounds_fit(audio, bands, heard);
    out.rival_margin = require_no_close_rival(audio, heard);
    out.decode_ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    return out;
}

CommandListener::WarpVote CommandListener::count_votes(const speech::Audio& audio, const Bands& bands,
                                                       const std::vector<speech::Transcript>& readings) {
    const auto first = std::find_if(readings.begin(), readings.end(), was_heard);
    const auto dissent = std::find_if(first, readings.end(), [&](const speech::Transcript& r) {
        return was_heard(r) && !same_mission(first->text, r.text, vocabulary_);
    });
    const auto index = [&](auto it) { return static_cast<std::size_t>(it - readings.begin()); };
    if (dissent == readings.end()) return {index(first), std::nullopt, std::nullopt};
    const auto majority = std::find_if(readings.begin(), readings.end(), [&](const speech::Transcript& r) {
        return was_heard(r) &&
               std::count_if(readings.begin(), readings.end(), [&](const speech::Transcript& o) {
                   return was_heard(o) && same_mission(r.text, o.text, vocabulary_);
               }) >= 2;
    });
    const auto heard_two_ways = [&] {
        return TextError(differing_words(first->text, dissent->text),
                         "heard two ways: say it again, or type it", {}, {first->text, dissent->text});
    };
    if (majority == readings.end()) throw heard_two_ways();
    const std::optional<int> lead = least_lead(audio, majority->text, readings);
    if (lead && *lead >= kVoteMargin) return {index(majority), lead, std::nullopt};
    // The others' missions are no rival where each of their readings is refuted.
    std::optional<HeardCommand::Refuted> refuted;
    for (const speech::Transcript& r : readings) {
        if (!was_heard(r) || same_mission(majority->text, r.text, vocabulary_)) continue;
        refuted = refutation(audio, bands, r, majority->text);
        if (!refuted) break;
    }
    if (!refuted) throw heard_two_ways();
    return {index(majority), lead, refuted};
}

std::optional<HeardCommand::Refuted> CommandListener::refutation(const speech::Audio& audio,
                                                                 const Bands& bands,
                                                                 const speech::Transcript& reading,
                                                                 const std::string& standing) {
    const Departure d = departure(reading.text, standing);
    const auto deciding = [&](const std::vector<std::string>& words) {
        return std::all_of(words.begin(), words.end(),
                           [&](const std::string& w) { return deciding_words_.count(w) > 0; });
    };
    if (d.a.empty() || !deciding(d.a) || !deciding(d.b)) return std::nullopt;
    try {
        require_sounds_fit(audio, bands, reading);
    } catch (const TextError& e) {
        if (std::find(d.a.begin(), d.a.end(), e.phrase()) != d.a.end())
            return HeardCommand::Refuted{reading.text, e.what()};
    }
    return std::nullopt;
}

void CommandListener::require_sounds_fit(const speech::Audio& audio, const Bands& bands,
                                         const speech::Transcript& reading) {
    require_deciding_words_said(reading);
    require_onsets_heard(reading, bands.high);
    require_no_plural_hiss(reading, bands.high);
    require_voicing_at_onsets(reading, bands.voicing);
    const speech::Transcript aligned = aligned_phones(audio, reading);
    require_no_held_phone(reading, aligned.words);
    require_no_nasal_left_over(reading, aligned.words);
    require_no_nasal_held_for_two(reading, aligned.words);
}

std::optional<int> CommandListener::least_lead(const speech::Audio& audio, const std::string& reading,
                                               const std::vector<speech::Transcript>& readings) {
    std::vector<std::string> texts;
    for (const speech::Transcript& r : readings)
        if (was_heard(r) && std::find(texts.begin(), texts.end(), r.text) == texts.end())
            texts.push_back(r.text);
    std::vector<std::future<std::vector<std::optional<int>>>> fits;
    for (std::size_t w = 0; w < warps.size(); ++w)
        fits.push_back(std::async(std::launch::async, [&, w] { return fits_at(w, audio, texts); }));
    std::vector<bool> ours;  // whether texts[t] gives `reading`'s mission
    for (const std::string& text : texts) ours.push_back(same_mission(reading, text, vocabulary_));
    std::optional<int> least;
    for (auto& f : fits) {
        const std::vector<std::optional<int>> at_warp = f.get();
        std::optional<int> same, other;  // the best fit of `reading`'s mission, and of any other
        for (std::size_t t = 0; t < texts.size(); ++t) {
            std::optional<int>& side = ours[t] ? same : other;
            if (at_warp[t]) side = std::max(side.value_or(*at_warp[t]), *at_warp[t]);
        }
        if (!same) return std::nullopt;
        if (other) least = std::min(least.value_or(*same - *other), *same - *other);
    }
    return least;
}

std::vector<std::optional<int>> CommandListener::fits_at(std::size_t warp, const speech::Audio& audio,
                                                         const std::vector<std::string>& texts) {
    std::vector<std::optional<int>> out;
    for (const std::string& text : texts) {
        const speech::Transcript fit = rival_judges_[warp]->align(audio, word_units(text));
        out.push_back(fit.words.empty() ? std::nullopt : std::optional<int>(fit.score));
    }
    return out;
}

void CommandListener::require_deciding_words_said(const speech::Transcript& heard) const {
    for (const speech::WordTiming& w : heard.words)
        if (deciding_words_.count(w.word) &&
            w.end_s - w.start_s < static_cast<double>(w.phones.size()) * kShortestPhone_s)
            throw TextError(w.word, "heard too briefly to be sure it was said: say it again, or type it");
}

void CommandListener::require_onsets_heard(const speech::Transcript& heard,
                                           const speech::HighBand& band) const {
    for (const speech::WordTiming& w : heard.words) {
        if (!deciding_words_.count(w.word) || w.phones.empty()) continue;
        const bool sibilant = speech::is_sibilant(w.phones.front());
        if (!sibilant && !speech::is_weak_fricative(w.phones.front())) continue;
        const bool hissed = hisses(band, w.start_s, onset_end(w));
        if (hissed != sibilant)
            throw TextError(w.word, std::string(hissed ? "began with a hiss like an 's'"
                                                       : "began without the hiss of its 's'") +
                                        ": say it again, or type it");
    }
}

void CommandListener::require_no_plural_hiss(const speech::Transcript& heard,
                                             const speech::HighBand& band) const {
    const std::vector<speech::WordTiming>& words = heard.words;
    for (std::size_t i = 0; i < words.size(); ++i) {
        const speech::WordTiming& w = words[i];
        if (w.word != "minute") continue;
        const double tail_end = i + 1 < words.size() ? onset_end(words[i + 1]) : w.end_s + kPluralTail_s;
        if (hisses(band, w.end_s - kOnsetShare * duration(w), tail_end))
            throw TextError(i > 0 ? words[i - 1].word + " minute" : "minute",
                            "ended in a hiss like the 's' of \"minutes\": say it again, or type it");
    }
}

void CommandListener::require_voicing_at_onsets(const speech::Transcript& heard,
                                                const speech::VoicingBand& band) const {
    const std::vector<speech::WordTiming>& words = heard.words;
    for (std::size_t i = 0; i < words.size(); ++i) {
        const speech::WordTiming& w = words[i];
        if (!deciding_words_.count(w.word) || w.phones.empty()) continue;
        const std::string& first = first_sound(w);
        const speech::WordTiming* before = i > 0 && !words[i - 1].phones.empty() ? &words[i - 1] : nullptr;
        // After a voiceless sound ("that") its own silence runs into the
        // word's: only a run longer than that one sound's shows the word's.
        const bool after_voiceless = before && speech::is_voiceless(before->phones.back());
        if (speech::is_sonorant(first)) {
            const double refused_at = after_voiceless ? kLeastSilenceAfterVoiceless_s : kSonorantSilence_s;
            if (band.silence_at_s(w.start_s, w.start_s + kVoicedOnset_s) + 1e-9 >= refused_at)
                throw TextError(w.word, "began silent where its /" + lower_case(first) +
                                            "/ hums: say it again, or type it");
            continue;
        }
        if (!speech::is_voiceless(first)) continue;
        // After a nasal a stop's closure is the nasal's own, humming on
        // until the release ("room two").
        if (speech::is_voiceless_stop(first) && before && is_nasal(before->phones.back())) continue;
        const double least = after_voiceless ? kLeastSilenceAfterVoiceless_s : kLeastSilence_s;
        if (band.silence_at_s(w.start_s - kClosureLead_s, onset_end(w)) + 1e-9 < least)
            throw TextError(w.word, "began humming where its /" + lower_case(first) +
                                        "/ is silent: say it again, or type it");
    }
}

speech::Transcript CommandListener::aligned_phones(const speech::Audio& audio,
                                                   const speech::Transcript& heard) {
    const std::vector<speech::AlignmentUnit> sequence = phone_units(heard);
    speech::Transcript phones = recognizers_[0]->align(audio, sequence);
    if (phones.words.size() != sequence.size())
        throw TextError("", "could not be followed sound by sound: say it again, or type it");
    return phones;
}

std::optional<int> CommandListener::require_no_close_rival(const speech::Audio& audio,
                                                           const speech::Transcript& heard) {
    const std::vector<std::string> words = speech::words_of(heard.text);
    const std::vector<SpokenNumber> numbers = numbers_in(words);
    if (numbers.empty()) return std::nullopt;
    std::vector<std::string> grammars;
    for (const SpokenNumber& number : numbers)
        grammars.push_back(other_number_grammar(vocabulary_, grammar_, words, number));
    const std::vector<std::optional<RivalFit>> own = rivals_at(0, audio, heard, numbers, grammars);
    std::optional<int> least;
    for (std::size_t n = 0; n < numbers.size(); ++n) {
        if (!own[n]) continue;
        least = std::min(least.value_or(own[n]->margin), own[n]->margin);
        if (own[n]->margin < kRivalMargin) refuse_for_rival(heard, numbers[n], *own[n], "nearly as well");
    }
    // Only numbers whose rival came near at the model's own warp are
    // weighed again at the others, each warp's judge on a thread of its own.
    std::vector<std::string> near = grammars;
    for (std::size_t n = 0; n < numbers.size(); ++n)
        if (!own[n] || own[n]->margin >= kRivalRecheckBelow) near[n].clear();
    if (std::all_of(near.begin(), near.end(), [](const std::string& g) { return g.empty(); })) return least;
    std::vector<std::future<std::vector<std::optional<RivalFit>>>> others;
    for (std::size_t i = 1; i < warps.size(); ++i)
        others.push_back(
            std::async(std::launch::async, [&, i] { return rivals_at(i, audio, heard, numbers, near); }));
    for (auto& f : others) {
        const std::vector<std::optional<RivalFit>> at_warp = f.get();
        for (std::size_t n = 0; n < numbers.size(); ++n)
            if (at_warp[n] && at_warp[n]->margin < kRivalLeadAtOtherWarps)
                refuse_for_rival(heard, numbers[n], *at_warp[n], "as well or better");
    }
    return least;
}

void CommandListener::refuse_for_rival(const speech::Transcript& heard, const SpokenNumber& number,
                                       const RivalFit& rival, const std::string& how) {
    const bool left_out =
        numbers_in(speech::words_of(rival.text)).size() < numbers_in(speech::words_of(heard.text)).size();
    const std::string instead =
        left_out ? "the command without it" : "\"" + differing_words(rival.text, heard.text) + "\"";
    throw TextError(speech::joined(speech::words_of(heard.text), number.begin, number.end),
                    "heard, but " + instead + " fits the sound " + how + ": say it again, or type it", {},
                    {heard.text, rival.text});
}

std::vector<std::optional<CommandListener::RivalFit>> CommandListener::rivals_at(
    std::size_t warp, const speech::Audio& audio, const speech::Transcript& heard,
    const std::vector<SpokenNumber>& numbers, const std::vector<std::string>& grammars) {
    speech::Recognizer& judge = *rival_judges_[warp];
    const speech::Transcript said = judge.align(audio, word_units(heard.text));
    if (said.words.empty())
        throw TextError("", "could not be followed word by word: say it again, or type it");
    std::vector<std::optional<RivalFit>> out(numbers.size());
    for (std::size_t n = 0; n < numbers.size(); ++n) {
        if (grammars[n].empty()) continue;
        // Decoded under the grammar of all rivals, whose numbers each weigh
        // the same, then alone: its score, like the reading's, is then the
        // sound's alone.
        const speech::Transcript rival = judge.recognize(audio, grammars[n]);
        if (rival.text.empty()) continue;  // no rival survives the beams: each fits worse
        if (onsets_told_apart(heard, rival, numbers[n].begin)) continue;
        const speech::Transcript fit = judge.align(audio, word_units(rival.text));
        if (!fit.words.empty()) out[n] = RivalFit{rival.text, said.score - fit.score};
    }
    return out;
}

void CommandListener::require_no_held_phone(const speech::Transcript& heard,
                                            const std::vector<speech::WordTiming>& phones) const {
    const std::vector<speech::WordTiming>& words = heard.words;
    std::size_t at = 0;  // the unit words[i]'s phone j is aligned as
    for (std::size_t i = 0; i + 1 < words.size(); ++i)
        for (std::size_t j = 0; j < words[i].phones.size(); ++j, ++at)
            if (deciding_words_.count(words[i].word) && duration(phones[at]) > kHeldPhone * pace(phones, at))
                throw TextError(words[i].word, "held its /" + lower_case(words[i].phones[j]) +
                                                   "/ as long as several sounds: say it again, or type it");
}

void CommandListener::require_no_nasal_left_over(const speech::Transcript& heard,
                                                 const std::vector<speech::WordTiming>& phones) const {
    const std::vector<speech::WordTiming>& words = heard.words;
    std::size_t begins = 0;  // the unit words[i] begins at
    for (std::size_t i = 0; i + 1 < words.size(); begins += words[i++].phones.size()) {
        const std::optional<std::string> twin = teen_twin(words[i].word);
        if (!twin || words[i + 1].phones.empty() || !is_nasal(words[i + 1].phones.front())) continue;
        const std::size_t at = begins + words[i].phones.size();  // the nasal's unit
        if (duration(phones[at]) > kLeftOverNasal * pace(phones, at))
            throw TextError(words[i].word, "may have been \"" + *twin + "\", its /n/ run into \"" +
                                               words[i + 1].word + "\": say it again, or type it");
    }
}

void CommandListener::require_no_nasal_held_for_two(const speech::Transcript& heard,
                                                    const std::vector<speech::WordTiming>& phones) const {
    const std::vector<speech::WordTiming>& words = heard.words;
    std::size_t ends = 0;  // the unit after words[i - 1]'s last
    for (std::size_t i = 1; i < words.size(); ++i) {
        ends += words[i - 1].phones.size();
        const speech::WordTiming& w = words[i];
        if (!deciding_words_.count(w.word) || w.phones.empty() || words[i - 1].phones.empty() ||
            words[i - 1].phones.back() != "N")
            continue;
        const std::string& first = first_sound(w);
        if (speech::is_sonorant(first) && !is_nasal(first) &&
            duration(phones[ends - 1]) > kNasalHeldForTwo * pace(phones, ends - 1))
            throw TextError(w.word, "may have begun with an /n/, run into \"" + words[i - 1].word +
                                        "\": say it again, or type it");
    }
}

}  // namespace plansim::mission
