#pragma once
// Speech recognition with pocketsphinx (Debian's 0.8/5prealpha API) and its
// US-English acoustic model, listening with a JSGF grammar. The general
// language model cannot understand espeak-ng's voice; a grammar over the
// messages' vocabulary can.
//
// Each Recognizer owns one decoder. recognize() locks it, so an instance may be
// shared between threads (they take turns); for parallel recognition give each
// thread its own Recognizer. Each utterance is decoded whole, normalised by its
// own cepstral mean, so a result does not depend on what the decoder heard
// before.
#include <filesystem>
#include <memory>
#include <mutex>
#include <set>
#include <string>
#include <vector>

#include "sim/speech/audio.hpp"

struct ps_decoder_s;

namespace plansim::speech {

// A word of the hypothesis and when it was heard, in seconds from the start.
struct WordTiming {
    std::string word;
    double start_s = 0, end_s = 0;
    // The pronunciation heard, in the dictionary's phones ("F AY V"); a phone
    // takes the model 30 ms at the least.
    std::vector<std::string> phones;
};

struct Transcript {
    std::string text;               // the words heard, lower case; empty when nothing was
    double confidence = 0.0;        // posterior probability of the hypothesis, 0..1
    int score = 0;                  // pocketsphinx's path score (log domain)
    double decode_ms = 0.0;         // wall-clock time of the decoding
    std::vector<WordTiming> words;  // the words heard, silences and fillers left out
};

// One unit of a sequence to align: a word of the grammar, or a phone of the
// acoustic model ("M") aligned as a word of its own.
struct AlignmentUnit {
    std::string text;
    bool is_phone = false;
};

struct RecognizerOptions {
    std::filesystem::path acoustic_model = "/usr/share/pocketsphinx/model/en-us/en-us";
    std::filesystem::path dictionary = "/usr/share/pocketsphinx/model/en-us/cmudict-en-us.dict";
    // pocketsphinx's log; empty: a per-process file in the temporary directory.
    std::filesystem::path log_file;
    // Vocal tract length normalisation: the filter bank's frequency axis
    // scaled by this factor (pocketsphinx's inverse_linear warp); 1 leaves
    // the features as the model was trained on. A voice heard the same at
    // several warps is heard surely (command_listener.hpp).
    double frequency_warp = 1.0;
    // pocketsphinx's pruning: paths (-beam, -pbeam) and word exits (-wbeam)
    // this far below the frame's best are dropped; the defaults are its own.
    double beam = 1e-48, word_beam = 7e-29;
    // Gaussians scored per frame in each of the model's codebooks (-topn; the
    // en-us model has 128 a codebook); pocketsphinx's default is 4.
    int gaussians = 4;
    // Score every senone each frame (-compallsen), not only those the search
    // needs. pocketsphinx scales a frame's scores by the best Gaussian of the
    // codebooks it evaluated, so only then are the path scores of two
    // searches over one recording on one scale (a rival's margin,
    // command_listener.hpp).
    bool all_senones = false;
};

// Those of `wanted` that a pocketsphinx dictionary has (alternative
// pronunciations, "two(2)", folded in), so that a grammar can leave out what
// the recogniser cannot hear.
std::set<std::string> dictionary_words(const std::filesystem::path& dictionary,
                                       const std::vector<std::string>& wanted);

class Recognizer {
public:
    static constexpr int sample_rate = 16000;

    // words: every word the grammar uses, each checked against the dictionary.
    // Throws std::runtime_error naming the missing model file, the word missing
    // from the dictionary, or the log file, when pocketsphinx rejects the grammar.
    Recognizer(const std::string& jsgf, const std::vector<std::string>& words,
               RecognizerOptions options = {});
    ~Recognizer();
    Recognizer(const Recognizer&) = delete;
    Recognizer& operator=(const Recognizer&) = delete;

    // audio must be 16 kHz mono. Throws std::invalid_argument otherwise and
    // std::runtime_error when the decoder fails.
    Transcript recognize(const Audio& audio);
    // The same, under another grammar over words of the first (a reading
    // with another number in place of one heard), replaced each call.
    Transcript recognize(const Audio& audio, const std::string& jsgf);

    // Where each unit of `sequence` lies in `audio` (16 kHz mono): the audio
    // decoded under a grammar of the sequence alone, each phone unit a word
    // of one phone, so that the segmentation gives its boundaries (this
    // pocketsphinx has no public phone aligner). A phone unit comes back as
    // its phone ("M"); the score is the sequence's path score. No words when
    // no path through the sequence survives the beams. Throws
    // std::invalid_argument for a word the dictionary lacks or a phone the
    // model lacks, std::runtime_error when the decoder fails.
    Transcript align(const Audio& audio, const std::vector<AlignmentUnit>& sequence);

    const std::filesystem::path& log_file() const { return options_.log_file; }

private:
    // The current search over the whole utterance; the lock held.
    Transcript decode(const Audio& audio);
    // The decoder's word for a phone unit ("ph-m"), added on first use.
    std::string phone_word(const std::string& phone);

    // The phones of a dictionary entry ("two(2)"), none when it has none.
    std::vector<std::string> phones_of(const std::string& pronunciation) const;

    RecognizerOptions options_;
    ps_decoder_s* decoder_ = nullptr;
    std::set<std::string> phone_words_;
    std::mutex lock_;
};

}  // namespace plansim::speech
