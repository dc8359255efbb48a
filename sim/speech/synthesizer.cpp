#include "sim/speech/synthesizer.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <cstring>
#include <mutex>
#include <stdexcept>

#include <espeak-ng/speak_lib.h>

namespace plansim::speech {
namespace {

// espeak-ng carries state from one utterance into the next (the same text
// synthesised twice in a row differs in length and samples), and has no reset.
// So this process initialises it once and never synthesises itself: every
// synthesis runs in a forked child, which starts from that same initialised
// state, sends its samples back through a pipe and exits. The lock keeps
// other threads out of espeak-ng while a child is forked.
std::mutex& espeak_lock() {
    static std::mutex lock;
    return lock;
}

int collect_samples(short* wav, int count, espeak_EVENT* events) {
    auto* out = static_cast<std::vector<std::int16_t>*>(events->user_data);
    if (wav != nullptr && count > 0) out->insert(out->end(), wav, wav + count);
    return 0;  // go on synthesising
}

// Initialises espeak-ng once; returns its output sample rate. Call with the lock held.
int espeak_sample_rate() {
    static const int rate = [] {
        const int r = espeak_Initialize(AUDIO_OUTPUT_SYNCHRONOUS, 0, nullptr, espeakINITIALIZE_DONT_EXIT);
        if (r <= 0)
            throw std::runtime_error("espeak-ng: initialisation failed (is espeak-ng-data installed?)");
        espeak_SetSynthCallback(collect_samples);
        return r;
    }();
    return rate;
}

// What a child reports before its samples.
enum class ChildStatus : std::int32_t { ok, no_voice, synthesis_failed };

bool write_all(int fd, const void* data, std::size_t size) {
    const auto* p = static_cast<const char*>(data);
    while (size > 0) {
        const ssize_t n = ::write(fd, p, size);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) return false;
        p += n;
        size -= static_cast<std::size_t>(n);
    }
    return true;
}

[[noreturn]] void run_child(int fd, const VoiceOptions& options, const std::string& text) {
    std::vector<std::int16_t> samples;
    ChildStatus status = ChildStatus::ok;
    if (espeak_SetVoiceByName(options.voice.c_str()) != EE_OK ||
        espeak_SetParameter(espeakRATE, options.words_per_minute, 0) != EE_OK)
        status = ChildStatus::no_voice;
    else if (espeak_Synth(text.c_str(), text.size() + 1, 0, POS_CHARACTER, 0, espeakCHARS_UTF8, nullptr,
                          &samples) != EE_OK)
        status = ChildStatus::synthesis_failed;
    const bool sent = write_all(fd, &status, sizeof status) &&
                      write_all(fd, samples.data(), samples.size() * sizeof(std::int16_t));
    ::_exit(sent ? 0 : 1);  // no atexit handlers, no destructors of the parent's objects
}

std::string read_all(int fd) {
    std::string bytes;
    char chunk[65536];
    for (;;) {
        const ssize_t n = ::read(fd, chunk, sizeof chunk);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) break;
        bytes.append(chunk, static_cast<std::size_t>(n));
    }
    return bytes;
}

// Synthesises in a child process; throws std::runtime_error naming what failed.
std::vector<std::int16_t> synthesize_in_child(const VoiceOptions& options, const std::string& text) {
    int fds[2];
    if (::pipe(fds) != 0) throw std::runtime_error(std::string("espeak-ng: pipe: ") + std::strerror(errno));
    const pid_t pid = ::fork();
    if (pid < 0) {
        ::close(fds[0]);
        ::close(fds[1]);
        throw std::runtime_error(std::string("espeak-ng: fork: ") + std::strerror(errno));
    }
    if (pid == 0) {
        ::close(fds[0]);
        run_child(fds[1], options, text);
    }
    ::close(fds[1]);
    const std::string bytes = read_all(fds[0]);
    ::close(fds[0]);
    int wstatus = 0;
    while (::waitpid(pid, &wstatus, 0) < 0 && errno == EINTR) {
    }
    ChildStatus status{};
    if (!WIFEXITED(wstatus) || WEXITSTATUS(wstatus) != 0 || bytes.size() < sizeof status)
        throw std::runtime_error("espeak-ng: the synthesis process failed for \"" + text + "\"");
    std::memcpy(&status, bytes.data(), sizeof status);
    if (status == ChildStatus::no_voice)
        throw std::runtime_error("espeak-ng: no voice named '" + options.voice + "'");
    if (status != ChildStatus::ok)
        throw std::runtime_error("espeak-ng: synthesis of \"" + text + "\" failed");
    std::vector<std::int16_t> samples((bytes.size() - sizeof status) / sizeof(std::int16_t));
    std::memcpy(samples.data(), bytes.data() + sizeof status, samples.size() * sizeof(std::int16_t));
    return samples;
}

}  // namespace

Synthesizer::Synthesizer(VoiceOptions options) : options_(std::move(options)) {
    if (options_.words_per_minute < espeakRATE_MINIMUM || options_.words_per_minute > espeakRATE_MAXIMUM)
        throw std::invalid_argument("words_per_minute " + std::to_string(options_.words_per_minute) +
                                    " is outside espeak-ng's " + std::to_string(espeakRATE_MINIMUM) + ".." +
                                    std::to_string(espeakRATE_MAXIMUM));
    synthesize(".");  // fails now, not at the first message, for a voice espeak-ng lacks
}

Audio Synthesizer::synthesize(const std::string& text) const {
    std::lock_guard guard(espeak_lock());
    Audio audio;
    audio.sample_rate = espeak_sample_rate();
    audio.samples = synthesize_in_child(options_, text);
    return audio;
}

}  // namespace plansim::speech
