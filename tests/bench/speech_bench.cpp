// The speech bench (issue 7, item 4): synthesis time, recognition time per
// second of audio, and how often the exam-reminder messages are recognised and
// matched over a sweep of room SNRs, and what the listener's band measures
// (sibilance, voicing) cost on the same recordings. Prints medians and a table.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <string>
#include <vector>

#include "sim/speech/sibilance.hpp"
#include "sim/speech/speech_channel.hpp"
#include "sim/speech/spoken_number.hpp"
#include "sim/speech/voicing.hpp"

namespace speech = plansim::speech;

namespace {

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v.empty() ? 0.0 : v[v.size() / 2];
}

// Both band measures of a recording, in ms per second of its audio.
double band_measures_ms_per_s(const speech::Audio& recording) {
    const auto start = std::chrono::steady_clock::now();
    const speech::HighBand high(recording);
    const speech::VoicingBand voicing(recording);
    const double ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    return ms / recording.seconds();
}

}  // namespace

int main(int argc, char** argv) {
    // Usage: plansim-bench-speech [SEEDS]: SEEDS runs of the five messages per SNR (default 20).
    const int seeds = argc > 1 ? std::stoi(argv[1]) : 20;
    const int number_seeds = std::min(seeds, 4);
    const std::vector<std::string> rooms = {"one", "two", "three", "four", "five"};
    const std::vector<int> minutes = {5, 10, 20, 25, 45};
    speech::SpeechChannel channel(speech::MessageTemplate(speech::MessageTemplate::exam_reminder, rooms));

    std::vector<double> synth_ms, decode_ms_per_s, total_ms, bands_ms_per_s;
    std::printf("SNR dB  matched/said  nothing heard  wrong content  median confidence\n");
    for (double snr : {30.0, 20.0, 15.0, 12.0, 10.0, 8.0, 6.0, 3.0, 0.0, -2.0, -5.0, -10.0}) {
        int said = 0, matched = 0, silent = 0, wrong = 0;
        std::vector<double> confidence;
        for (int seed = 0; seed < seeds; ++seed) {
            for (std::size_t r = 0; r < rooms.size(); ++r) {
                const speech::Message m{rooms[r], minutes[(r + seed) % minutes.size()]};
                const auto u = channel.say(m, {snr}, 1000 * seed + r);
                ++said;
                matched += u.check.matched;
                silent += u.transcript.text.empty();
                wrong += u.check.heard && !u.check.matched;
                confidence.push_back(u.transcript.confidence);
                synth_ms.push_back(u.synthesis_ms);
                decode_ms_per_s.push_back(u.transcript.decode_ms / u.heard.seconds());
                total_ms.push_back(u.synthesis_ms + u.transcript.decode_ms);
                bands_ms_per_s.push_back(band_measures_ms_per_s(u.heard));
            }
        }
        std::printf("%6.0f  %5d/%-6d  %13d  %13d  %17.3f\n", snr, matched, said, silent, wrong,
                    median(confidence));
    }
    // Which minute values the recogniser mistakes for another at a moderate SNR:
    // the ones a mission should not choose.
    std::printf("\nminutes misheard at 10 dB (room one, seeds 0..%d):", number_seeds - 1);
    int misheard = 0;
    for (int n = 1; n <= speech::max_spoken_number; ++n) {
        for (int seed = 0; seed < number_seeds; ++seed) {
            const auto u = channel.say({"one", n}, {10.0}, seed);
            if (u.check.matched) continue;
            ++misheard;
            std::printf(" %d->%s", n,
                        u.check.heard ? std::to_string(u.check.heard->minutes).c_str() : "nothing");
        }
    }
    std::printf("%s\n", misheard == 0 ? " none" : "");
    std::printf("\nmedian synthesis: %.1f ms per message\n", median(synth_ms));
    std::printf("median recognition: %.1f ms per second of audio\n", median(decode_ms_per_s));
    std::printf("median synthesis + recognition: %.1f ms per message\n", median(total_ms));
    std::printf("median band measures (high band and voicing): %.2f ms per second of audio\n",
                median(bands_ms_per_s));
    return 0;
}
