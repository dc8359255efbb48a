#include "sim/speech/synthesizer.hpp"

#include <espeak-ng/speak_lib.h>

#include <mutex>
#include <stdexcept>

namespace plansim::speech {
namespace {

std::mutex& espeak_lock() {
  static std::mutex lock;
  return lock;
}

int collect_samples(short* wav, int count, espeak_EVENT* events) {
  auto* out = static_cast<Audio*>(events->user_data);
  if (wav != nullptr && count > 0) out->samples.insert(out->samples.end(), wav, wav + count);
  return 0;  // go on synthesising
}

// Initialises espeak-ng once; returns its output sample rate. Call with the lock held.
int espeak_sample_rate() {
  static const int rate = [] {
    const int r = espeak_Initialize(AUDIO_OUTPUT_SYNCHRONOUS, 0, nullptr, espeakINITIALIZE_DONT_EXIT);
    if (r <= 0) throw std::runtime_error("espeak-ng: initialisation failed (is espeak-ng-data installed?)");
    espeak_SetSynthCallback(collect_samples);
    return r;
  }();
  return rate;
}

}  // namespace

Synthesizer::Synthesizer(VoiceOptions options) : options_(std::move(options)) {
  if (options_.words_per_minute < espeakRATE_MINIMUM || options_.words_per_minute > espeakRATE_MAXIMUM)
    throw std::invalid_argument("words_per_minute " + std::to_string(options_.words_per_minute) +
                                " is outside espeak-ng's " + std::to_string(espeakRATE_MINIMUM) + ".." +
                                std::to_string(espeakRATE_MAXIMUM));
  std::lock_guard guard(espeak_lock());
  espeak_sample_rate();
  if (espeak_SetVoiceByName(options_.voice.c_str()) != EE_OK)
    throw std::runtime_error("espeak-ng: no voice named '" + options_.voice + "'");
}

Audio Synthesizer::synthesize(const std::string& text) const {
  std::lock_guard guard(espeak_lock());
  Audio audio;
  audio.sample_rate = espeak_sample_rate();
  // Voice and rate are global in espeak-ng: set them for every synthesis, as
  // another Synthesizer may have changed them since.
  if (espeak_SetVoiceByName(options_.voice.c_str()) != EE_OK ||
      espeak_SetParameter(espeakRATE, options_.words_per_minute, 0) != EE_OK)
    throw std::runtime_error("espeak-ng: cannot set voice '" + options_.voice + "'");
  const espeak_ERROR err = espeak_Synth(text.c_str(), text.size() + 1, 0, POS_CHARACTER, 0,
                                        espeakCHARS_UTF8, nullptr, &audio);
  if (err != EE_OK) throw std::runtime_error("espeak-ng: synthesis of \"" + text + "\" failed");
  return audio;
}

}  // namespace plansim::speech
