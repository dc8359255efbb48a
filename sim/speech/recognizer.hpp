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
    int phones = 0;  // of the pronunciation heard; a phone takes the model 30 ms at the least
};

struct Transcript {
    std::string text;               // the words heard, lower case; empty when nothing was
    double confidence = 0.0;        // posterior probability of the hypothesis, 0..1
    int score = 0;                  // pocketsphinx's path score (log domain)
    double decode_ms = 0.0;         // wall-clock time of the decoding
    std::vector<WordTiming> words;  // the words heard, silences and fillers left out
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

    const std::filesystem::path& log_file() const { return options_.log_file; }

private:
    // The phones of a dictionary entry ("two(2)"), 0 when it has none.
    int phones_of(const std::string& pronunciation) const;

    RecognizerOptions options_;
    ps_decoder_s* decoder_ = nullptr;
    std::mutex lock_;
};

}  // namespace plansim::speech
