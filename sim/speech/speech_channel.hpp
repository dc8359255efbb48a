#pragma once
// The whole speak-and-listen path in one call, for the `speak` action
// controller: the message is synthesised, resampled to the recogniser's rate,
// played into the room with its noise, recognised, and checked against what
// was said. Deterministic for a seed (decode_ms and synthesis_ms aside).
// Thread safety: as Recognizer's; say() calls on one channel take turns.
#include <cstdint>
#include <filesystem>
#include <string>

#include "sim/speech/audio.hpp"
#include "sim/speech/message.hpp"
#include "sim/speech/message_check.hpp"
#include "sim/speech/recognizer.hpp"
#include "sim/speech/resampler.hpp"
#include "sim/speech/room_acoustics.hpp"
#include "sim/speech/synthesizer.hpp"

namespace plansim::speech {

struct SpeechChannelOptions {
    VoiceOptions voice;
    RoomAcoustics room;
    MessageCheck check;
    RecognizerOptions recognizer;
};

struct Utterance {
    Message said;
    std::string text;  // what the robot said, as words
    Audio spoken;      // the synthesised utterance, at the synthesiser's rate
    Audio heard;       // what the room's microphone recorded, 16 kHz
    Transcript transcript;
    CheckResult check;
    double synthesis_ms = 0.0;
};

class SpeechChannel {
public:
    // Throws what Synthesizer and Recognizer throw.
    explicit SpeechChannel(MessageTemplate message_template, SpeechChannelOptions options = {});

    // Throws std::invalid_argument for a message the template cannot say.
    Utterance say(const Message& message, const RoomNoise& noise, std::uint64_t seed);

    const MessageTemplate& message_template() const { return template_; }

private:
    MessageTemplate template_;
    SpeechChannelOptions options_;
    Synthesizer synthesizer_;
    Recognizer recognizer_;
    Resampler resampler_;
};

// The mission artifacts of one utterance: DIR/STEM.spoken.wav,
// DIR/STEM.heard.wav and DIR/STEM.txt (said, heard, confidence, verdict).
// Throws std::runtime_error naming the file that cannot be written.
void write_artifacts(const Utterance& utterance, const std::filesystem::path& dir, const std::string& stem);

}  // namespace plansim::speech
