#include "sim/speech/speech_channel.hpp"

#include <chrono>
#include <fstream>
#include <stdexcept>

#include "sim/speech/wav.hpp"

namespace plansim::speech {
namespace {

// espeak-ng's output rate; Synthesizer reports the rate with every Audio and
// the Resampler rejects any other.
constexpr int espeak_rate = 22050;

}  // namespace

SpeechChannel::SpeechChannel(MessageTemplate message_template, SpeechChannelOptions options)
    : template_(std::move(message_template)),
      options_(std::move(options)),
      synthesizer_(options_.voice),
      recognizer_(template_.jsgf(), template_.vocabulary(), options_.recognizer),
      resampler_(espeak_rate, Recognizer::sample_rate) {}

Utterance SpeechChannel::say(const Message& message, const RoomNoise& noise, std::uint64_t seed) {
    Utterance u;
    u.said = message;
    u.text = template_.text(message);
    const auto start = std::chrono::steady_clock::now();
    u.spoken = synthesizer_.synthesize(u.text);
    u.synthesis_ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    u.heard = options_.room.play(resampler_(u.spoken), noise, seed);
    u.transcript = recognizer_.recognize(u.heard);
    u.check = options_.check.check(template_, message, u.transcript);
    return u;
}

void write_artifacts(const Utterance& utterance, const std::filesystem::path& dir, const std::string& stem) {
    write_wav(dir / (stem + ".spoken.wav"), utterance.spoken);
    write_wav(dir / (stem + ".heard.wav"), utterance.heard);
    const auto path = dir / (stem + ".txt");
    std::ofstream out(path);
    out << "said: " << utterance.text << "\n"
        << "heard: " << utterance.transcript.text << "\n"
        << "confidence: " << utterance.transcript.confidence << "\n"
        << "matched: " << (utterance.check.matched ? "yes" : "no") << "\n"
        << "reason: " << utterance.check.reason << "\n";
    if (!out) throw std::runtime_error(path.string() + ": write failed");
}

}  // namespace plansim::speech
