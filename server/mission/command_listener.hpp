// A mission said aloud: the audio heard under the world's command grammar
// (command_grammar.hpp) by several recognisers, each listening through
// another vocal tract length (a frequency warp of the filter bank). A
// command every warp hears as the same mission is heard surely; where two
// warps hear different missions the command is refused with both readings,
// never guessed. In noise "ten" can become "fifty three", and a wrong number
// is a wrong mission.
//
// A warp's search prunes, and can slip where the sound does not: two warps
// that heard one mission outvote the third when each warp's judge (below),
// weighing every reading heard as that one sentence, finds theirs fitting
// better by kVoteMargin, the dissenting warp's own judge too. Where a judge
// sides with the dissent, or with the two by less, the command is refused.
// Where the judges do not outvote it, a dissent that departs from the two in
// deciding words alone is judged by the checks below: where one refuses a
// word it departs in (a "five" heard too briefly, a "fifty" whose /n/ runs
// on into "minutes" where the two heard "fifteen"), it is no rival, and the
// two stand as if the third had heard nothing. The two are never overruled
// that way: a lone warp's reading stands without a vote only where the
// others heard nothing at all.
//
// Warps can agree on a mistake: a burst of noise heard as one more room
// ("rooms two five and four") by all three. Such a word is squeezed into
// near the least time the model can give it, so a word that tells places or
// numbers apart, heard in under kShortestPhone_s a phone, refuses the command.
//
// Warps also agree on "sixty" heard as "fifty": the cepstra blur /s/ and /f/
// in white noise. The recording does not: above 4 kHz an /s/ stands over the
// noise within a few dB of the vowels, an /f/ or /th/ 10 dB further under
// (sim/speech/sibilance.hpp). A deciding word that begins with one of them
// is refused when its first sound is the other.
//
// They agree on "ninety" heard as "twenty" and "nine" as "five" after
// "there are": the voice hums through the /n/ where a /t/'s closure or an
// /f/ would fall silent (sim/speech/voicing.hpp). A deciding word that
// begins with a voiceless consonant the voice does not stop for is refused.
// After "that" the /t/'s own silence runs into the word, so there the
// silence must outlast that one sound's.
//
// The other way round, they agree on en-gb-x-rp's "ends in twelve" heard as
// "ends in one": a deciding word that begins with a voiced sound where the
// voice falls silent is refused too.
//
// They agree on en-gb-x-rp's "there are nine minutes left" heard as "one
// minute remains", the number's agreement taking noun and verb along; the
// /s/ of "minutes" still hisses where that "minute" ends, and refuses it.
//
// And they agree on "fifteen minutes" heard as "fifty minutes": the -teen's
// final /n/ runs into the /m/ after it, and the stress that tells the two
// apart is nothing the model scores. The /n/ is still there: aligned phone by
// phone under the reading heard, that /m/ takes the time of two nasals. A -ty
// number heard before a nasal that long is refused. The other way round,
// "ends in nine minutes" heard as "ends in one minute": the /n/ of "nine"
// runs into the /n/ of "in", which then takes the time of two. A deciding
// word that begins with a vowel, liquid or glide after an /n/ that long is
// refused.
//
// The same alignment shows en-gb-x-rp's "twelve minutes" heard as "two
// minutes": the /uw/ of that "two" held as long as the /uw w eh l v/ it
// stands for, four times the speaker's pace. A deciding word one of whose
// phones is held that long, anywhere but at the end of the command (where a
// speaker slows), is refused.
//
// Last, each number heard is weighed against its best rival: the reading as
// heard but for that number, any other in its place (minutes agreeing with
// their noun and verb), or, for a room in a list, the list without it (noise
// can make a number long enough for the duration check). Both are scored as
// that one sentence by a recogniser that evaluates every senone each frame:
// pocketsphinx scales a frame's scores by the best Gaussian of the codebooks
// its search evaluated, so only then are two searches' scores on one scale
// (as first tried, with the rival decoded under the whole grammar and only
// the search's codebooks, the margin refused right readings and passed wrong
// ones alike). en-gb-x-rp's "ends in nine minutes" heard as "ends in one
// minute", with its /n/ of "in" held less than two, fits only 35 better than
// "five minutes". A rival closer than kRivalMargin refuses the command.
// Rivals are weighed at the other warps too, where the reading heard need
// only fit better, as warps that disagree on a number do not hear it surely:
// en-us+m3's same mistake fits 90 better than "nine minutes" at the model's
// own warp but 23 worse at the shorter vocal tract. Three rivals are not
// weighed, since they fit nearly as well said or not: the number heard with a
// word added ("fifty three" for "fifty"), a word noise holds at little cost;
// its -teen or -ty twin, which the -teen check judges; and one whose first
// sound the hiss check has told from the word's ("fifty" for "sixty"), which
// the model's cepstra blur. So the margin does not stand in for the checks
// above.
#pragma once

#include <array>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "server/mission/command_grammar.hpp"
#include "server/mission/command_vocabulary.hpp"
#include "sim/speech/audio.hpp"
#include "sim/speech/recognizer.hpp"
#include "sim/speech/sibilance.hpp"
#include "sim/speech/voicing.hpp"

namespace plansim::mission {

struct HeardCommand {
    // The words heard, lower case: at the model's own warp (or the first that
    // heard any), or where two outvoted the third, the first of those two.
    std::string text;
    int hearings = 0;      // how many warps heard a command; the others heard none at all
    double decode_ms = 0;  // wall-clock time of the decodings, which run side by side
    // How much better the reading heard fits the sound than the best that
    // says another number in its place, the least over its numbers, at the
    // model's own warp (pocketsphinx path-score units); none when it says
    // no number.
    std::optional<int> rival_margin;
    // Where the warps heard different missions, how much better the reading
    // that stands fits the sound than the best of another mission, the
    // least over the warps' judges; none when they heard one mission, or no
    // judge could weigh them.
    std::optional<int> vote_margin;
    // Where the warps heard two missions, the judges' lead fell short of
    // kVoteMargin (vote_margin says by how much; it can be negative) and the
    // mission fewer warps heard was refuted by the checks of its sounds:
    // that reading, and the refusal it would have got.
    struct Refuted {
        std::string reading;
        std::string because;
    };
    std::optional<Refuted> refuted;
};

class CommandListener {
public:
    // The model's own warp, then a shorter and a longer vocal tract: about
    // the spread between speakers of one sex.
    static constexpr std::array<double, 3> warps = {1.0, 0.9, 1.1};
    // The model's least is 30 ms a phone (three states, a 10 ms frame each).
    // Of 1,360 such words that 240 test hearings at three warps heard as
    // said, the shortest took 60 ms a phone; the six noise made up, 33 to 47.
    static constexpr double kShortestPhone_s = 0.045;
    // Heard with less noise than this below its level, a recording gets
    // white noise up to it (speech::raise_noise_floor): at 40 dB, another
    // number was heard for espeak-ng's -teen and -ty ("thirteen" as
    // "thirty") in 24 of 42 hearings, with the floor raised in 1.
    static constexpr double kQuietestNoise_dB = 20.0;
    // A word's first sound is the first 30 % of its span (the /s/ of "sixty"
    // takes 20 %), and it is sibilant when its peak above 4 kHz stands less
    // than this under the recording's vowels (speech::HighBand::speech_db).
    // Of 170 numbers said at 10 and 20 dB, /s/ peaked 3.3-6.6 dB under them,
    // /f/ and /th/ 10.7 or more (docs/mission-text.md, "Spoken").
    static constexpr double kOnsetShare = 0.3;
    static constexpr double kSibilantUnderSpeech_dB = 8.5;
    // The same hiss ends "minutes": from the last 30 % of a "minute" heard to
    // the first 30 % of the word after (or kPluralTail_s after it, last), a
    // "minute" heard for en-gb-x-rp's "nine minutes left" peaked 4.4-5.5 dB
    // under the vowels, a "minute" said 9.4 or more (2026-12-24, 10 and
    // 20 dB, three sentences). Sentence-final, en-gb-x-rp says "minutes"
    // with no /s/ above 4 kHz, and that mistake is not caught.
    static constexpr double kPluralTail_s = 0.15;
    // The nasal after a -ty number, the command aligned phone by phone,
    // against the mean of its other phones: after a -teen said and a -ty
    // heard it took 1.2-1.9 of it, after a -ty said 0.4-1.1 (79 hearings at
    // 10 dB in two sentences, docs/mission-text.md).
    static constexpr double kLeftOverNasal = 1.15;
    // A phone of a deciding word, the command aligned phone by phone,
    // against the mean of its other phones: the /uw/ of a "two" heard for
    // en-gb-x-rp's "twelve" took 3.4-4.0 of it; of words said, none before
    // the command's last took more than 2.5 (564 hearings: the test's 240,
    // and 1-20 and 30-90 in two sentences, 2026-12-24). The last word, said
    // slower, took up to 3.4.
    static constexpr double kHeldPhone = 3.0;
    // The /n/ before a deciding word that begins with a vowel, liquid or
    // glide, against the same mean: before a "one" said after "in" it took
    // 0.72-1.14, before a "one" heard for "nine" 1.25-2.10, but for one 1.12
    // (draws 20-28 of "ends in one minute" and "ends in nine minutes", three
    // voices at 10 and 20 dB, and draws 0-12 of the nine by en-gb-x-rp at
    // 10 dB; 2026-12-24). Before "eight", "eleven", "eighteen" and "eighty"
    // said, 0.41-0.83. The two overlap: in draws 0-7 a said "one" took up
    // to 1.32, and 2 of 48 are refused; a refusal is asked again, a wrong
    // number is a wrong mission.
    static constexpr double kNasalHeldForTwo = 1.2;
    // A deciding word beginning with a voiceless consonant has the voice
    // stop for at least kLeastSilence_s (two 10 ms frames) from
    // kClosureLead_s before it (a /t/'s closure is given to the word before
    // as often as not) to the end of its first sound. After "there are",
    // heard as "twenty" for "ninety" or "five" for "nine", the /n/ hummed
    // on: no frame or one; said, the /t/ of "ten" and "twenty" and the /f/
    // of "five" were silent for 20 ms or more, 30 ms but for one "ten"
    // (600 hearings at 10 and 20 dB, docs/mission-text.md). A silence is
    // counted whole, from wherever it began.
    static constexpr double kClosureLead_s = 0.05;
    static constexpr double kLeastSilence_s = 0.02;
    // After a voiceless sound its silence runs into the word's. The /t/ of
    // "that" alone, before "ninety" heard as "twenty" or "nine" as "five",
    // was silent 70-100 ms; with a said /t/, /f/ or /s/ after it 160-190 ms,
    // counting the frame where the /t/'s release sounds (276 hearings of
    // "warn room three that N minutes remain", 10 and 20 dB).
    static constexpr double kLeastSilenceAfterVoiceless_s = 0.11;
    // A deciding word that begins with a vowel, nasal, liquid or glide is
    // voiced from its start. A "one" said after "room" showed no silence,
    // after the /z/ of "rooms" (devoiced at the word's end) up to 40 ms; the
    // /t/ of "twelve" heard as the /w/ of "one" after "ends in" 90-100 ms
    // (the test's 240 hearings; en-gb-x-rp at 10 dB, 2026-12-24). After a
    // voiceless sound, kLeastSilenceAfterVoiceless_s. The silence must reach
    // into the word's first kVoicedOnset_s: that /t/ fell silent 10-50 ms
    // after the "one" heard began, the /t/ inside a said "eighteen" or
    // "eighty" 80-100 ms after its /ey/ did.
    static constexpr double kSonorantSilence_s = 0.06;
    static constexpr double kVoicedOnset_s = 0.06;
    // How much better, in pocketsphinx path-score units, the reading heard
    // must fit the sound than its best rival. Of numbers said and heard
    // right, the closest rival weighed came within 72 ("one" for a said
    // "nine"; 432 hearings of 1, 9 and 12 in three sentences) and 97 in the
    // test's 240 ("two" for "twelve"); the "one" heard for en-gb-x-rp's
    // "nine" in seed 1709, 35 (2026-12-24). A said "one" fits 900-2,100
    // better than "nine".
    static constexpr int kRivalMargin = 50;
    // At the other warps the reading heard need only fit better: there its
    // margin spreads wider, a said "twelve" fitting as little as 3 better
    // than "twenty one" and in two hearings 35 and 88 worse (en-gb-x-rp at
    // 20 dB; 528 hearings of the test and of 1, 9 and 12 after "ends in"),
    // the "one" heard for en-us+m3's "nine" in seed 14109 23 worse at 0.9.
    static constexpr int kRivalLeadAtOtherWarps = 1;
    // Only a number whose rival came within this at the model's own warp is
    // weighed at the others, where each judge costs about a warp's decoding:
    // of 1,087 numbers weighed at all three, none that fitted more than 254
    // better at its own warp came within 50 at another (2026-12-24); 12 %
    // fitted under 500 better.
    static constexpr int kRivalRecheckBelow = 500;
    // Where the warps hear different missions, how much better, at every
    // warp's judge, the best reading of the mission two of them heard must
    // fit the sound than each reading of another. In draws 4-11 of the
    // spoken test's commands (960 hearings, 46 disagreements), wrong
    // majorities had every judge on their side by 1, 6 and 101 (that one
    // refused by the duration check), right ones by 9 to 147 (2026-12-25).
    static constexpr int kVoteMargin = 30;

    // Throws std::runtime_error when the recogniser cannot start,
    // std::invalid_argument when no place of the world can be spoken.
    explicit CommandListener(const CommandVocabulary& vocabulary, speech::RecognizerOptions options = {});

    // recording: 16 kHz mono, heard with its noise floor raised to
    // kQuietestNoise_dB. Throws TextError when no warp hears a command, two
    // hear different missions and none outvote the others (with the words
    // they differ in and both readings), or a word that decides the mission
    // was heard too briefly, begins with a sound it does not have, holds a
    // sound long enough for more, may have been its -teen twin or begun with
    // an /n/ run into the word before, or "one minute" ends with the
    // plural's hiss; when another number fits the sound nearly as well as
    // one heard, at any warp (with both readings); or when the reading heard
    // cannot be aligned.
    HeardCommand hear(const speech::Audio& recording);

    const CommandGrammar& grammar() const { return grammar_; }

private:
    // What the checks of a reading's sounds hear in the recording.
    struct Bands {
        speech::HighBand high;
        speech::VoicingBand voicing;
    };
    struct WarpVote {
        std::size_t reading = 0;    // the index of the reading that stands
        std::optional<int> margin;  // HeardCommand::vote_margin
        std::optional<HeardCommand::Refuted> refuted;
    };
    // The reading that stands of those heard at each warp (one at least not
    // empty): the first, when every warp that heard a command heard its
    // mission; else the first of the mission two warps heard, when at every
    // warp its judge finds that mission fitting the sound better than any
    // other heard by kVoteMargin, or else when every reading of the others is
    // refuted (refutation). Throws TextError with the first two readings of
    // different missions otherwise.
    WarpVote count_votes(const speech::Audio& audio, const Bands& bands,
                         const std::vector<speech::Transcript>& readings);
    // Why `reading` cannot be what was said where it departs from
    // `standing`, the reading of the two warps: none unless it departs in
    // deciding words alone, on both sides and one at least its own, and a
    // check of its sounds (require_sounds_fit) refuses one of its own. Two
    // readings that depart further can both be wrong: "remind room one after
    // that tell room three and the lobby" heard by two warps for "... that
    // the exam ends in nineteen minutes", "... in ninety minutes" by the
    // third, its /n/ run on.
    std::optional<HeardCommand::Refuted> refutation(const speech::Audio& audio, const Bands& bands,
                                                    const speech::Transcript& reading,
                                                    const std::string& standing);
    // Throws the TextError of the first check of its sounds that `reading`
    // fails, in the order declared below.
    void require_sounds_fit(const speech::Audio& audio, const Bands& bands,
                            const speech::Transcript& reading);
    // How much better the readings of `reading`'s mission fit the sound than
    // the best of another among `readings`, the least over every warp's
    // judge; none where a judge can align none of those, or no judge any
    // other.
    std::optional<int> least_lead(const speech::Audio& audio, const std::string& reading,
                                  const std::vector<speech::Transcript>& readings);
    // How well each text fits the sound as that one sentence, as the judge at
    // `warp` scores it; none where no path through it survives the beams.
    std::vector<std::optional<int>> fits_at(std::size_t warp, const speech::Audio& audio,
                                            const std::vector<std::string>& texts);
    // Throws TextError naming the first deciding word heard too briefly.
    void require_deciding_words_said(const speech::Transcript& heard) const;
    // Throws TextError naming the first deciding word whose first sound, a
    // fricative, is sibilant where the word's is not, or the other way round.
    void require_onsets_heard(const speech::Transcript& heard, const speech::HighBand& band) const;
    // Throws TextError naming "one minute" where the recording hisses at its
    // end like the plural's /s/.
    void require_no_plural_hiss(const speech::Transcript& heard, const speech::HighBand& band) const;
    // Throws TextError naming the first deciding word that begins with a
    // voiceless consonant the voice hums through, or with a voiced sound
    // where the voice is silent.
    void require_voicing_at_onsets(const speech::Transcript& heard, const speech::VoicingBand& band) const;
    // The reading heard aligned phone by phone, a unit a phone; throws
    // TextError when no path through it survives the beams.
    speech::Transcript aligned_phones(const speech::Audio& audio, const speech::Transcript& heard);
    // The least margin of `heard` over the best reading with another number
    // in place of each of its numbers (or a room's left out of its list), at
    // the model's own warp; throws TextError naming the first number whose
    // rival comes within kRivalMargin there, or within kRivalLeadAtOtherWarps
    // at another warp (weighed there when within kRivalRecheckBelow at its
    // own).
    std::optional<int> require_no_close_rival(const speech::Audio& audio, const speech::Transcript& heard);
    struct RivalFit {
        std::string text;  // the rival reading
        int margin = 0;    // how much better `heard` fits the sound
    };
    // Throws the TextError naming `number`, with both readings, that says
    // the rival fits the sound `how` ("nearly as well").
    [[noreturn]] static void refuse_for_rival(const speech::Transcript& heard, const SpokenNumber& number,
                                              const RivalFit& rival, const std::string& how);
    // Each number's best rival as the judge at `warp` weighs it, under
    // grammars[i] for numbers[i] (none where a rival is not weighed); throws
    // TextError when the reading heard cannot be aligned.
    std::vector<std::optional<RivalFit>> rivals_at(std::size_t warp, const speech::Audio& audio,
                                                   const speech::Transcript& heard,
                                                   const std::vector<SpokenNumber>& numbers,
                                                   const std::vector<std::string>& grammars);
    // Throws TextError naming the first deciding word but the last one of
    // whose phones is held long enough for sounds it lacks.
    void require_no_held_phone(const speech::Transcript& heard,
                               const std::vector<speech::WordTiming>& phones) const;
    // Throws TextError naming the first -ty number whose nasal after it is
    // long enough to hold its -teen twin's /n/ too.
    void require_no_nasal_left_over(const speech::Transcript& heard,
                                    const std::vector<speech::WordTiming>& phones) const;
    // Throws TextError naming the first deciding word beginning with a vowel,
    // liquid or glide whose /n/ before it is long enough to hold an /n/ of
    // the word's own.
    void require_no_nasal_held_for_two(const speech::Transcript& heard,
                                       const std::vector<speech::WordTiming>& phones) const;

    CommandVocabulary vocabulary_;
    CommandGrammar grammar_;
    // The words that tell one mission from another: numbers, and each word
    // that only one place's names have ("three", "dock"; not "room").
    std::set<std::string> deciding_words_;
    std::array<std::unique_ptr<speech::Recognizer>, warps.size()> recognizers_;
    // At each warp, scoring every codebook: weigh a reading against its
    // rivals, and the warps' readings against each other, whose scores must
    // be on one scale.
    std::array<std::unique_ptr<speech::Recognizer>, warps.size()> rival_judges_;
};

}  // namespace plansim::mission
