#include "sim/speech/sibilance.hpp"

#include <gtest/gtest.h>

#include <stdexcept>

#include "sim/speech/resampler.hpp"
#include "sim/speech/room_acoustics.hpp"
#include "sim/speech/synthesizer.hpp"
#include "tests/speech/tones.hpp"

namespace speech = plansim::speech;

using speech::testing::append_tone;
using speech::testing::kPad_s;

// A vowel-like tone is 70 dB down above 4 kHz: the band holds only the room's
// noise, whose loudest frame is a dB or two over its quietest tenth.
TEST(HighBand, AToneBelowTheCutoffLeavesOnlyTheNoise) {
    speech::Audio tone{16000, {}};
    append_tone(tone, 500.0, 1.0);
    const speech::HighBand band(speech::RoomAcoustics{}.play(tone, {10.0}, 3));
    EXPECT_NEAR(band.speech_db(), 10.0, 1.5);
    EXPECT_LT(band.peak_db(kPad_s, kPad_s + 1.0), 3.0);
}

// Energy above the cutoff stands over the band's noise about as far as the
// loudest frames stand over the whole noise (the band holds half of that
// white noise); energy below it does not.
TEST(HighBand, EnergyAboveTheCutoffStandsAsFarAsTheSpeech) {
    speech::Audio utterance{16000, {}};
    append_tone(utterance, 500.0, 0.4);
    append_tone(utterance, 6000.0, 0.2);
    append_tone(utterance, 500.0, 0.4);
    const speech::HighBand band(speech::RoomAcoustics{}.play(utterance, {10.0}, 4));
    EXPECT_GT(band.peak_db(kPad_s + 0.45, kPad_s + 0.55), band.speech_db() - 2.0);
    EXPECT_LT(band.peak_db(kPad_s, kPad_s + 0.35), band.speech_db() - 6.0);
    EXPECT_LT(band.peak_db(kPad_s + 0.65, kPad_s + 1.0), band.speech_db() - 6.0);
}

// What the listener relies on: at 10 dB the /s/ of espeak-ng's "sixty"
// peaks above 4 kHz well over the /f/ of "fifty" and the /th/ of "thirty".
TEST(HighBand, SixtyBeginsWithAHissFiftyAndThirtyDoNot) {
    const speech::Synthesizer voice;
    const speech::Resampler to_16k(22050, 16000);
    const auto onset = [&](const char* word, std::uint64_t seed) {
        const speech::HighBand band(
            speech::RoomAcoustics{}.play(to_16k(voice.synthesize(word)), {10.0}, seed));
        return band.peak_db(kPad_s, kPad_s + 0.15) - band.speech_db();
    };
    for (std::uint64_t seed = 1; seed <= 3; ++seed) {
        EXPECT_GT(onset("sixty", seed), -3.0) << seed;
        EXPECT_LT(onset("fifty", seed), -5.0) << seed;
        EXPECT_LT(onset("thirty", seed), -5.0) << seed;
    }
}

TEST(HighBand, NeedsABandAboveTheCutoff) {
    speech::Audio narrow{8000, std::vector<std::int16_t>(8000, 0)};
    EXPECT_THROW(speech::HighBand{narrow}, std::invalid_argument);
}

TEST(Sibilance, TellsTheLoudFricativesFromTheWeak) {
    for (const char* p : {"S", "Z", "SH", "ZH"}) {
        EXPECT_TRUE(speech::is_sibilant(p)) << p;
        EXPECT_FALSE(speech::is_weak_fricative(p)) << p;
    }
    for (const char* p : {"F", "V", "TH", "DH"}) {
        EXPECT_TRUE(speech::is_weak_fricative(p)) << p;
        EXPECT_FALSE(speech::is_sibilant(p)) << p;
    }
    EXPECT_FALSE(speech::is_sibilant("IY"));
    EXPECT_FALSE(speech::is_weak_fricative("T"));
}
