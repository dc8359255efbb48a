#include "sim/speech/recognizer.hpp"

#include <pocketsphinx.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdarg>
#include <cstdio>
#include <fstream>
#include <mutex>
#include <set>
#include <sstream>
#include <stdexcept>

#include <sphinxbase/ckd_alloc.h>
#include <sphinxbase/err.h>
#include <sphinxbase/fsg_model.h>
#include <sphinxbase/jsgf.h>

namespace plansim::speech {
namespace {

void require_file(const std::filesystem::path& path, const char* what) {
    if (!std::filesystem::exists(path))
        throw std::runtime_error(std::string("recognizer: ") + what + " " + path.string() +
                                 " not found (is pocketsphinx-en-us installed?)");
}

// pocketsphinx logs each search of each utterance at INFO, some 16 KB a
// command: a server's log would grow for as long as it listens. Its
// warnings and errors are what a failure needs, and all that is kept.
void log_warnings_only(void* /*unused*/, err_lvl_t level, const char* format, ...) {
    FILE* log = err_get_logfp();
    if (level < ERR_WARN || log == nullptr) return;
    va_list args;
    va_start(args, format);
    std::vfprintf(log, format, args);
    va_end(args);
    std::fflush(log);
}

// What ps_set_jsgf_string does, without its leak: this pocketsphinx never
// frees the parsed grammar.
constexpr const char* kGrammarSearch = "grammar";      // the grammar recognize() listens with
constexpr const char* kAlignmentSearch = "alignment";  // align()'s, replaced each call
constexpr const char* kOtherGrammarSearch = "other";   // recognize(audio, jsgf)'s, likewise
constexpr const char* kPhoneWordPrefix = "ph-";

bool set_grammar(ps_decoder_t* decoder, const std::string& jsgf_text, const char* search) {
    jsgf_t* jsgf = jsgf_parse_string(jsgf_text.c_str(), nullptr);
    if (jsgf == nullptr) return false;
    jsgf_rule_t* rule = jsgf_get_public_rule(jsgf);
    fsg_model_t* fsg = rule == nullptr ? nullptr
                                       : jsgf_build_fsg(jsgf, rule, ps_get_logmath(decoder),
                                                        cmd_ln_float32_r(ps_get_config(decoder), "-lw"));
    jsgf_grammar_free(jsgf);
    if (fsg == nullptr) return false;
    const bool ok = ps_set_fsg(decoder, search, fsg) == 0 && ps_set_search(decoder, search) == 0;
    fsg_model_free(fsg);  // the search holds its own reference
    return ok;
}

// The dictionary's entries for `wanted` (alternative pronunciations, "two(2)",
// folded in): the words found and their lines.
std::pair<std::set<std::string>, std::string> dictionary_entries(const std::filesystem::path& dict,
                                                                 const std::vector<std::string>& wanted) {
    const std::set<std::string> want(wanted.begin(), wanted.end());
    std::pair<std::set<std::string>, std::string> out;
    std::ifstream in(dict);
    std::string line;
    while (std::getline(in, line)) {
        std::string word = line.substr(0, line.find_first_of(" \t("));
        if (!want.count(word)) continue;
        out.first.insert(std::move(word));
        out.second += line + "\n";
    }
    return out;
}

// A dictionary of just the grammar's words, for the decoder to load: all of
// cmudict's 135,000 took 0.26 s and 22 MB of each decoder, and a mission
// starts one for its notifications. Removed once the decoder has read it.
class DictionaryExcerpt {
public:
    explicit DictionaryExcerpt(const std::string& entries) {
        static std::atomic<int> count{0};
        path_ = std::filesystem::temp_directory_path() /
                ("plansim-dictionary-" + std::to_string(getpid()) + "-" + std::to_string(count++) + ".dict");
        std::ofstream out(path_);
        if (!(out << entries).flush())
            throw std::runtime_error("recognizer: cannot write the dictionary excerpt " + path_.string());
    }
    ~DictionaryExcerpt() {
        std::error_code ignored;
        std::filesystem::remove(path_, ignored);
    }
    const std::filesystem::path& path() const { return path_; }

private:
    std::filesystem::path path_;
};

}  // namespace

std::set<std::string> dictionary_words(const std::filesystem::path& dict,
                                       const std::vector<std::string>& wanted) {
    return dictionary_entries(dict, wanted).first;
}

Recognizer::Recognizer(const std::string& jsgf, const std::vector<std::string>& words,
                       RecognizerOptions options)
    : options_(std::move(options)) {
    require_file(options_.acoustic_model / "mdef", "acoustic model");
    require_file(options_.dictionary, "dictionary");
    const auto [known, entries] = dictionary_entries(options_.dictionary, words);
    for (const std::string& w : words)
        if (!known.count(w))
            throw std::runtime_error("recognizer: the word '" + w + "' is not in the dictionary " +
                                     options_.dictionary.string());
    // Not /dev/null: pocketsphinx's error messages go to this file too.
    if (options_.log_file.empty())
        options_.log_file = std::filesystem::temp_directory_path() /
                            ("plansim-pocketsphinx-" + std::to_string(getpid()) + ".log");

    static std::once_flag quieted;
    std::call_once(quieted, [] { err_set_callback(log_warnings_only, nullptr); });

    const DictionaryExcerpt dictionary(entries);
    cmd_ln_t* config = cmd_ln_init(nullptr, ps_args(), TRUE, "-hmm", options_.acoustic_model.c_str(), "-dict",
                                   dictionary.path().c_str(), "-logfn", options_.log_file.c_str(),
                                   "-samprate", "16000", nullptr);
    if (config == nullptr)
        throw std::runtime_error("recognizer: pocketsphinx rejected its configuration; see " +
                                 options_.log_file.string());
    cmd_ln_set_float_r(config, "-beam", options_.beam);
    cmd_ln_set_float_r(config, "-pbeam", options_.beam);
    cmd_ln_set_float_r(config, "-wbeam", options_.word_beam);
    cmd_ln_set_int_r(config, "-topn", options_.gaussians);
    if (options_.all_senones) cmd_ln_set_boolean_r(config, "-compallsen", TRUE);
    if (options_.frequency_warp != 1.0) {
        cmd_ln_set_str_r(config, "-warp_type", "inverse_linear");
        cmd_ln_set_str_r(config, "-warp_params", std::to_string(options_.frequency_warp).c_str());
    }
    decoder_ = ps_init(config);
    cmd_ln_free_r(config);  // the decoder holds its own reference
    if (decoder_ == nullptr)
        throw std::runtime_error("recognizer: pocketsphinx did not start; see " + options_.log_file.string());
    if (!set_grammar(decoder_, jsgf, kGrammarSearch)) {
        ps_free(decoder_);
        throw std::runtime_error("recognizer: pocketsphinx rejected the grammar; see " +
                                 options_.log_file.string());
    }
}

Recognizer::~Recognizer() { ps_free(decoder_); }

std::vector<std::string> Recognizer::phones_of(const std::string& pronunciation) const {
    char* phones = ps_lookup_word(decoder_, pronunciation.c_str());
    if (phones == nullptr) return {};
    std::istringstream in(phones);
    ckd_free(phones);
    std::vector<std::string> out;
    for (std::string phone; in >> phone;) out.push_back(std::move(phone));
    return out;
}

Transcript Recognizer::recognize(const Audio& audio) {
    std::lock_guard guard(lock_);
    if (ps_set_search(decoder_, kGrammarSearch) < 0)
        throw std::runtime_error("recognizer: the grammar search is gone; see " + options_.log_file.string());
    return decode(audio);
}

Transcript Recognizer::recognize(const Audio& audio, const std::string& jsgf) {
    std::lock_guard guard(lock_);
    if (!set_grammar(decoder_, jsgf, kOtherGrammarSearch))
        throw std::runtime_error("recognizer: pocketsphinx rejected the grammar; see " +
                                 options_.log_file.string());
    return decode(audio);
}

Transcript Recognizer::align(const Audio& audio, const std::vector<AlignmentUnit>& sequence) {
    std::lock_guard guard(lock_);
    std::string rule;
    for (const AlignmentUnit& unit : sequence) {
        if (!unit.is_phone && ps_lookup_word(decoder_, unit.text.c_str()) == nullptr)
            throw std::invalid_argument("recognizer: cannot align '" + unit.text +
                                        "', not in the dictionary");
        rule += " " + (unit.is_phone ? phone_word(unit.text) : unit.text);
    }
    if (!set_grammar(decoder_, "#JSGF V1.0;\ngrammar alignment;\npublic <sequence> =" + rule + ";\n",
                     kAlignmentSearch))
        throw std::runtime_error("recognizer: pocketsphinx rejected the alignment; see " +
                                 options_.log_file.string());
    Transcript out = decode(audio);
    for (WordTiming& w : out.words)
        if (w.word.starts_with(kPhoneWordPrefix)) w.word = w.phones.front();
    return out;
}

std::string Recognizer::phone_word(const std::string& phone) {
    std::string word = kPhoneWordPrefix;
    for (const char c : phone) word += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    if (phone_words_.count(word)) return word;
    if (ps_add_word(decoder_, word.c_str(), phone.c_str(), FALSE) < 0)
        throw std::invalid_argument("recognizer: the acoustic model has no phone '" + phone + "'");
    phone_words_.insert(word);
    return word;
}

Transcript Recognizer::decode(const Audio& audio) {
    if (audio.sample_rate != sample_rate)
        throw std::invalid_argument("recognizer: audio at " + std::to_string(audio.sample_rate) +
                                    " Hz, needs " + std::to_string(sample_rate) + " Hz");
    const auto start = std::chrono::steady_clock::now();
    // The whole utterance in one call (full_utt): the model's batch cepstral
    // mean normalisation then uses this utterance's own mean. Fed block by
    // block, the live mean carried over from earlier utterances and changed
    // the result; restoring a snapshot of it before each one cost accuracy.
    ps_start_stream(decoder_);
    if (ps_start_utt(decoder_) < 0 ||
        ps_process_raw(decoder_, audio.samples.data(), audio.samples.size(), FALSE, TRUE) < 0 ||
        ps_end_utt(decoder_) < 0)
        throw std::runtime_error("recognizer: decoding failed; see " + options_.log_file.string());
    Transcript transcript;
    const char* hyp = ps_get_hyp(decoder_, &transcript.score);
    if (hyp != nullptr) transcript.text = hyp;
    transcript.confidence =
        hyp != nullptr ? logmath_exp(ps_get_logmath(decoder_), ps_get_prob(decoder_)) : 0.0;
    const double frame_s = 1.0 / cmd_ln_int32_r(ps_get_config(decoder_), "-frate");
    for (ps_seg_t* seg = hyp ? ps_seg_iter(decoder_) : nullptr; seg != nullptr; seg = ps_seg_next(seg)) {
        const std::string heard = ps_seg_word(seg);
        const std::string word = heard.substr(0, heard.find('('));  // "two(2)": an alternative pronunciation
        if (word.empty() || word.front() == '<' || word.front() == '[') continue;  // <s>, <sil>, [NOISE]
        int first = 0, last = 0;
        ps_seg_frames(seg, &first, &last);
        transcript.words.push_back({word, first * frame_s, (last + 1) * frame_s, phones_of(heard)});
    }
    transcript.decode_ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    return transcript;
}

}  // namespace plansim::speech
