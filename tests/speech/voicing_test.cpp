#include "sim/speech/voicing.hpp"

#include <gtest/gtest.h>

#include <stdexcept>

#include "sim/speech/room_acoustics.hpp"
#include "tests/speech/tones.hpp"

namespace speech = plansim::speech;

namespace {

using speech::testing::append_tone;
using speech::testing::kPad_s;

// A hum at 200 Hz (a voice's pitch), broken by `gap_s` of something else at
// `gap_hz`, in the room at 10 dB.
speech::VoicingBand hum_broken_by(double gap_hz, double gap_s, std::uint64_t seed) {
    speech::Audio utterance{16000, {}};
    append_tone(utterance, 200.0, 0.4);
    append_tone(utterance, gap_hz, gap_s);
    append_tone(utterance, 200.0, 0.4);
    return speech::VoicingBand(speech::RoomAcoustics{}.play(utterance, {10.0}, seed));
}

}  // namespace

// A stop's closure: the hum stops, and the band falls to the noise for as
// long as the closure lasts, give or take a frame.
TEST(VoicingBand, ASilentClosureInAHumIsMeasured) {
    for (std::uint64_t seed = 1; seed <= 3; ++seed) {
        const speech::VoicingBand band = hum_broken_by(0.0, 0.06, seed);
        EXPECT_NEAR(band.silence_at_s(kPad_s + 0.3, kPad_s + 0.56), 0.06, 0.015) << seed;
        EXPECT_EQ(band.silence_at_s(kPad_s, kPad_s + 0.38), 0.0) << seed;
        EXPECT_EQ(band.silence_at_s(kPad_s + 0.48, kPad_s + 0.85), 0.0) << seed;
    }
}

// A closure that began before the window is counted whole: the /t/ of
// "that" runs on into the word after it.
TEST(VoicingBand, ASilenceIsCountedWholeFromWhereItBegan) {
    const speech::VoicingBand band = hum_broken_by(0.0, 0.1, 6);
    EXPECT_NEAR(band.silence_at_s(kPad_s + 0.47, kPad_s + 0.48), 0.1, 0.015);
}

// A stop's release sounds across the band for a frame; the silence goes on
// through it. Three frames of voice end it.
TEST(VoicingBand, ASingleLoudFrameDoesNotBreakASilence) {
    const auto silence_around = [](double release_s) {
        speech::Audio utterance{16000, {}};
        append_tone(utterance, 200.0, 0.4);
        append_tone(utterance, 0.0, 0.06);
        append_tone(utterance, 200.0, release_s);
        append_tone(utterance, 0.0, 0.06);
        append_tone(utterance, 200.0, 0.4);
        return speech::VoicingBand(speech::RoomAcoustics{}.play(utterance, {10.0}, 7))
            .silence_at_s(kPad_s + 0.3, kPad_s + 0.7);
    };
    EXPECT_GT(silence_around(0.005), 0.09);  // both silences, and the frame between
    EXPECT_NEAR(silence_around(0.03), 0.06, 0.015);
}

// A fricative's noise lies above the band: an /s/-like tone at 5 kHz is as
// silent there as a closure.
TEST(VoicingBand, EnergyAboveTheBandIsSilentInIt) {
    const speech::VoicingBand band = hum_broken_by(5000.0, 0.1, 4);
    EXPECT_NEAR(band.silence_at_s(kPad_s + 0.3, kPad_s + 0.6), 0.1, 0.015);
}

// A nasal hums on: a second tone inside the band is no silence at all.
TEST(VoicingBand, AHumInTheBandIsNoSilence) {
    const speech::VoicingBand band = hum_broken_by(300.0, 0.1, 5);
    EXPECT_EQ(band.silence_at_s(kPad_s, kPad_s + 0.9), 0.0);
}

TEST(VoicingBand, NeedsTheBandInTheRecording) {
    speech::Audio narrow{800, std::vector<std::int16_t>(800, 0)};
    EXPECT_THROW(speech::VoicingBand{narrow}, std::invalid_argument);
}

TEST(Voicing, TellsTheVoicelessConsonantsFromTheVoiced) {
    for (const char* p : {"P", "T", "K"}) {
        EXPECT_TRUE(speech::is_voiceless_stop(p)) << p;
        EXPECT_TRUE(speech::is_voiceless(p)) << p;
    }
    for (const char* p : {"CH", "F", "TH", "S", "SH", "HH"}) {
        EXPECT_TRUE(speech::is_voiceless(p)) << p;
        EXPECT_FALSE(speech::is_voiceless_stop(p)) << p;
    }
    for (const char* p : {"B", "D", "G", "V", "DH", "Z", "N", "M", "AY", "W"})
        EXPECT_FALSE(speech::is_voiceless(p)) << p;
}

// Voiced from the first frame: no closure, no friction to fall silent in.
TEST(Voicing, TellsTheSonorantsFromTheObstruents) {
    for (const char* p : {"AA", "AH", "AY", "IY", "UW", "ER", "M", "N", "NG", "L", "R", "W", "Y"})
        EXPECT_TRUE(speech::is_sonorant(p)) << p;
    for (const char* p : {"B", "D", "G", "V", "DH", "Z", "T", "F", "S", "HH"})
        EXPECT_FALSE(speech::is_sonorant(p)) << p;
}
