#include "sim/speech/synthesizer.hpp"

#include <signal.h>
#include <sys/socket.h>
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
// So every synthesis runs in a fresh child of one process that initialised
// espeak-ng and does nothing else: the synthesis server, forked once, on the
// first synthesis. It forks a child per request, which starts from that same
// initialised state, sends its samples back through a pipe and exits.
// Forking the simulator itself for each utterance, as this did before, made
// every page of a large multithreaded process copy-on-write: a tenth of a
// campus mission's time went to page faults and the TLB flushes they cost
// the other threads.

// What a synthesis child reports, before its samples.
enum class ChildStatus : std::int32_t { ok, no_voice, synthesis_failed, no_espeak, child_failed };

// A request, then its voice and text.
struct RequestHeader {
    std::int32_t words_per_minute;
    std::uint32_t voice_size, text_size;
};

// An answer, then its samples.
struct AnswerHeader {
    ChildStatus status;
    std::int32_t sample_rate;
    std::uint64_t sample_count;
};

bool write_all(int fd, const void* data, std::size_t size) {
    const auto* p = static_cast<const char*>(data);
    while (size > 0) {
        const ssize_t n = ::send(fd, p, size, MSG_NOSIGNAL);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) return false;
        p += n;
        size -= static_cast<std::size_t>(n);
    }
    return true;
}

bool read_all(int fd, void* data, std::size_t size) {
    auto* p = static_cast<char*>(data);
    while (size > 0) {
        const ssize_t n = ::read(fd, p, size);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) return false;
        p += n;
        size -= static_cast<std::size_t>(n);
    }
    return true;
}

// --- The synthesis server's side ---

int collect_samples(short* wav, int count, espeak_EVENT* events) {
    auto* out = static_cast<std::vector<std::int16_t>*>(events->user_data);
    if (wav != nullptr && count > 0) out->insert(out->end(), wav, wav + count);
    return 0;  // go on synthesising
}

[[noreturn]] void synthesize_and_exit(int fd, const std::string& voice, int words_per_minute,
                                      const std::string& text) {
    std::vector<std::int16_t> samples;
    ChildStatus status = ChildStatus::ok;
    if (espeak_SetVoiceByName(voice.c_str()) != EE_OK ||
        espeak_SetParameter(espeakRATE, words_per_minute, 0) != EE_OK)
        status = ChildStatus::no_voice;
    else if (espeak_Synth(text.c_str(), text.size() + 1, 0, POS_CHARACTER, 0, espeakCHARS_UTF8, nullptr,
                          &samples) != EE_OK)
        status = ChildStatus::synthesis_failed;
    const bool sent = write_all(fd, &status, sizeof status) &&
                      write_all(fd, samples.data(), samples.size() * sizeof(std::int16_t));
    ::_exit(sent ? 0 : 1);  // no atexit handlers, no destructors of the simulator's objects
}

// Everything a synthesis child sent; false when it failed.
bool synthesize_in_child(const std::string& voice, int words_per_minute, const std::string& text,
                         ChildStatus& status, std::vector<std::int16_t>& samples) {
    int fds[2];
    if (::socketpair(AF_UNIX, SOCK_STREAM, 0, fds) != 0) return false;
    const pid_t pid = ::fork();
    if (pid == 0) {
        ::close(fds[0]);
        synthesize_and_exit(fds[1], voice, words_per_minute, text);
    }
    ::close(fds[1]);
    std::string bytes;
    char chunk[65536];
    for (ssize_t n; pid > 0 && (n = ::read(fds[0], chunk, sizeof chunk)) != 0;)
        if (n > 0)
            bytes.append(chunk, static_cast<std::size_t>(n));
        else if (errno != EINTR)
            break;
    ::close(fds[0]);
    int wstatus = 0;
    while (pid > 0 && ::waitpid(pid, &wstatus, 0) < 0 && errno == EINTR) {
    }
    if (pid < 0 || !WIFEXITED(wstatus) || WEXITSTATUS(wstatus) != 0 || bytes.size() < sizeof status)
        return false;
    std::memcpy(&status, bytes.data(), sizeof status);
    samples.resize((bytes.size() - sizeof status) / sizeof(std::int16_t));
    std::memcpy(samples.data(), bytes.data() + sizeof status, samples.size() * sizeof(std::int16_t));
    return true;
}

// The synthesis server's loop: one answer per request, until the simulator
// closes its end (it exited, or was killed).
[[noreturn]] void serve(int fd) {
    ::close_range(3, static_cast<unsigned>(fd) - 1, 0);  // the simulator's listening sockets, files, pipes
    ::close_range(static_cast<unsigned>(fd) + 1, ~0u, 0);
    sigset_t stop;  // Ctrl-C and scancel end the simulator, which ends this
    sigemptyset(&stop);
    sigaddset(&stop, SIGINT);
    sigaddset(&stop, SIGTERM);
    ::sigprocmask(SIG_BLOCK, &stop, nullptr);
    const int rate = espeak_Initialize(AUDIO_OUTPUT_SYNCHRONOUS, 0, nullptr, espeakINITIALIZE_DONT_EXIT);
    espeak_SetSynthCallback(collect_samples);
    for (RequestHeader request{}; read_all(fd, &request, sizeof request);) {
        std::string voice(request.voice_size, '\0'), text(request.text_size, '\0');
        if (!read_all(fd, voice.data(), voice.size()) || !read_all(fd, text.data(), text.size())) break;
        AnswerHeader answer{ChildStatus::no_espeak, rate, 0};
        std::vector<std::int16_t> samples;
        if (rate > 0 && !synthesize_in_child(voice, request.words_per_minute, text, answer.status, samples))
            answer.status = ChildStatus::child_failed;
        answer.sample_count = samples.size();
        if (!write_all(fd, &answer, sizeof answer) ||
            !write_all(fd, samples.data(), samples.size() * sizeof(std::int16_t)))
            break;
    }
    ::_exit(0);
}

// --- The simulator's side ---

class SynthesisServer {
public:
    static SynthesisServer& instance() {
        static SynthesisServer server;
        return server;
    }

    Audio synthesize(const VoiceOptions& options, const std::string& text) {
        std::lock_guard lock(mutex_);
        if (fd_ < 0) start();
        const RequestHeader request{options.words_per_minute, std::uint32_t(options.voice.size()),
                                    std::uint32_t(text.size())};
        AnswerHeader answer{};
        Audio audio;
        const bool asked = write_all(fd_, &request, sizeof request) &&
                           write_all(fd_, options.voice.data(), options.voice.size()) &&
                           write_all(fd_, text.data(), text.size());
        if (asked && read_all(fd_, &answer, sizeof answer)) {
            audio.samples.resize(answer.sample_count);
            if (read_all(fd_, audio.samples.data(), audio.samples.size() * sizeof(std::int16_t))) {
                audio.sample_rate = answer.sample_rate;
                return checked(answer.status, options, text, std::move(audio));
            }
        }
        stop();  // started again by the next synthesis
        throw std::runtime_error("espeak-ng: the synthesis server stopped while synthesising \"" + text +
                                 "\"");
    }

private:
    SynthesisServer() = default;
    ~SynthesisServer() { stop(); }

    void start() {
        int fds[2];
        if (::socketpair(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0, fds) != 0)
            throw std::runtime_error(std::string("espeak-ng: socketpair: ") + std::strerror(errno));
        pid_ = ::fork();
        if (pid_ < 0) {
            ::close(fds[0]);
            ::close(fds[1]);
            throw std::runtime_error(std::string("espeak-ng: fork: ") + std::strerror(errno));
        }
        if (pid_ == 0) serve(fds[1]);
        ::close(fds[1]);
        fd_ = fds[0];
    }

    void stop() {
        if (fd_ < 0) return;
        ::close(fd_);  // the server reads the end of file and exits
        fd_ = -1;
        while (::waitpid(pid_, nullptr, 0) < 0 && errno == EINTR) {
        }
    }

    static Audio checked(ChildStatus status, const VoiceOptions& options, const std::string& text,
                         Audio audio) {
        switch (status) {
            case ChildStatus::ok: return audio;
            case ChildStatus::no_voice:
                throw std::runtime_error("espeak-ng: no voice named '" + options.voice + "'");
            case ChildStatus::no_espeak:
                throw std::runtime_error("espeak-ng: initialisation failed (is espeak-ng-data installed?)");
            case ChildStatus::child_failed:
                throw std::runtime_error("espeak-ng: the synthesis process failed for \"" + text + "\"");
            case ChildStatus::synthesis_failed: break;
        }
        throw std::runtime_error("espeak-ng: synthesis of \"" + text + "\" failed");
    }

    std::mutex mutex_;  // one request at a time on the socket
    int fd_ = -1;
    pid_t pid_ = -1;
};

}  // namespace

Synthesizer::Synthesizer(VoiceOptions options) : options_(std::move(options)) {
    if (options_.words_per_minute < espeakRATE_MINIMUM || options_.words_per_minute > espeakRATE_MAXIMUM)
        throw std::invalid_argument("words_per_minute " + std::to_string(options_.words_per_minute) +
                                    " is outside espeak-ng's " + std::to_string(espeakRATE_MINIMUM) + ".." +
                                    std::to_string(espeakRATE_MAXIMUM));
    synthesize(".");  // fails now, not at the first message, for a voice espeak-ng lacks
}

Audio Synthesizer::synthesize(const std::string& text) const {
    return SynthesisServer::instance().synthesize(options_, text);
}

}  // namespace plansim::speech
