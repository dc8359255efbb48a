#include "sim/speech/resampler.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace speech = plansim::speech;

namespace {

speech::Audio tone(int rate, double hz, double seconds, double amplitude = 10000.0) {
    speech::Audio a{rate, {}};
    for (int i = 0; i < static_cast<int>(rate * seconds); ++i)
        a.samples.push_back(static_cast<std::int16_t>(
            std::lround(amplitude * std::sin(2 * std::numbers::pi * hz * i / rate))));
    return a;
}

// RMS over the middle, away from the edges where the filter runs off the ends.
double middle_rms(const speech::Audio& a) {
    double sum = 0;
    const std::size_t from = a.samples.size() / 4, to = 3 * a.samples.size() / 4;
    for (std::size_t i = from; i < to; ++i) sum += double(a.samples[i]) * a.samples[i];
    return std::sqrt(sum / (to - from));
}

}  // namespace

TEST(Resampler, KeepsSpeechBandTonesAndLength) {
    const speech::Resampler r(22050, 16000);
    const auto in = tone(22050, 1000.0, 1.0);
    const auto out = r(in);
    EXPECT_EQ(out.sample_rate, 16000);
    EXPECT_EQ(out.samples.size(), 16000u);
    EXPECT_NEAR(middle_rms(out) / middle_rms(in), 1.0, 0.01);
    // The tone is still a 1 kHz tone: compare with one made at 16 kHz.
    const auto expected = tone(16000, 1000.0, 1.0);
    double err = 0;
    for (std::size_t i = 4000; i < 12000; ++i) err += std::abs(out.samples[i] - expected.samples[i]);
    EXPECT_LT(err / 8000, 50.0);
}

TEST(Resampler, RemovesWhatWouldAlias) {
    // 10 kHz is above 16 kHz's Nyquist frequency: dropping samples would fold it
    // to 6 kHz; the low-pass filter removes it instead.
    const auto out = speech::Resampler(22050, 16000)(tone(22050, 10000.0, 1.0));
    EXPECT_LT(middle_rms(out), 10000.0 / std::sqrt(2.0) * 0.01);  // below -40 dB
}

TEST(Resampler, RejectsWrongRates) {
    EXPECT_THROW(speech::Resampler(0, 16000), std::invalid_argument);
    EXPECT_THROW(speech::Resampler(22050, 16000)(tone(16000, 100, 0.1)), std::invalid_argument);
}
