#include "sim/speech/room_acoustics.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace speech = plansim::speech;

namespace {

speech::Audio tone(double seconds) {
    speech::Audio a{16000, {}};
    for (int i = 0; i < static_cast<int>(16000 * seconds); ++i)
        a.samples.push_back(static_cast<std::int16_t>(
            std::lround(5000 * std::sin(2 * std::numbers::pi * 440.0 * i / 16000))));
    return a;
}

double power(const std::vector<double>& v) {
    double s = 0;
    for (double x : v) s += x * x;
    return s / v.size();
}

}  // namespace

TEST(RoomAcoustics, PadsAndMixesAtTheAskedSnr) {
    const speech::RoomAcoustics room;
    const auto speech_audio = tone(1.0);
    const auto heard = room.play(speech_audio, {5.0}, 42);
    const std::size_t pad = 16000 * 4 / 10;
    ASSERT_EQ(heard.samples.size(), speech_audio.samples.size() + 2 * pad);
    // The speech's gain is fixed by the recording level: recover it by least
    // squares, then the residual is the noise.
    double num = 0, den = 0;
    for (std::size_t i = 0; i < speech_audio.samples.size(); ++i) {
        num += double(heard.samples[pad + i]) * speech_audio.samples[i];
        den += double(speech_audio.samples[i]) * speech_audio.samples[i];
    }
    const double gain = num / den;
    std::vector<double> signal, noise;
    for (std::size_t i = 0; i < speech_audio.samples.size(); ++i) {
        signal.push_back(gain * speech_audio.samples[i]);
        noise.push_back(heard.samples[pad + i] - gain * speech_audio.samples[i]);
    }
    EXPECT_NEAR(10 * std::log10(power(signal) / power(noise)), 5.0, 0.2);
}

TEST(RoomAcoustics, QuietRoomIsNeverDigitalSilence) {
    const auto heard = speech::RoomAcoustics{}.play(tone(0.2), {200.0}, 1);
    int zeros_in_padding = 0, nonzero_in_padding = 0;
    for (std::size_t i = 0; i < 6400; ++i) (heard.samples[i] == 0 ? zeros_in_padding : nonzero_in_padding)++;
    EXPECT_GT(nonzero_in_padding, 3000) << zeros_in_padding;
}

TEST(RoomAcoustics, SameSeedSameSamplesOtherSeedOtherNoise) {
    const speech::RoomAcoustics room;
    const auto a = tone(0.5);
    EXPECT_EQ(room.play(a, {0.0}, 7), room.play(a, {0.0}, 7));
    EXPECT_NE(room.play(a, {0.0}, 7), room.play(a, {0.0}, 8));
}

TEST(RoomAcoustics, RejectsBadInput) {
    const speech::RoomAcoustics room;
    EXPECT_THROW(room.play({16000, {}}, {10.0}, 1), std::invalid_argument);
    EXPECT_THROW(room.play({16000, {0, 0, 0}}, {10.0}, 1), std::invalid_argument);
    EXPECT_THROW(room.play(tone(0.1), {std::nan("")}, 1), std::invalid_argument);
}

// A clean recording gets white noise up to the asked distance below its
// level; one as noisy already comes back as it was.
TEST(RoomAcoustics, RaisesOnlyANoiseFloorQuieterThanAsked) {
    speech::Audio clean = tone(1.0);
    clean.samples.insert(clean.samples.begin(), 8000, 0);  // half a second of silence first
    const auto raised = speech::raise_noise_floor(clean, 20.0, 3);
    ASSERT_EQ(raised.samples.size(), clean.samples.size());
    std::vector<double> silence(raised.samples.begin(), raised.samples.begin() + 8000), level;
    for (std::int16_t s : clean.samples) level.push_back(s);
    EXPECT_NEAR(10 * std::log10(power(level) / power(silence)), 20.0, 0.5);
    EXPECT_EQ(speech::raise_noise_floor(clean, 20.0, 3), raised);
    EXPECT_NE(speech::raise_noise_floor(clean, 20.0, 4), raised);

    const auto noisy = speech::RoomAcoustics{}.play(tone(1.0), {10.0}, 5);
    EXPECT_EQ(speech::raise_noise_floor(noisy, 20.0, 3), noisy);
}
