// plansim-bench-text: issue 19's numbers. The time to read a sentence into a
// mission on the campus (target < 5 ms each; median and p90 over a set of
// typical sentences, each read `--repeat` times), the time to hear a spoken
// command (synthesised by espeak-ng, 20 dB SNR), and how often the numbers
// whose -teen and -ty forms sound alike are heard right, refused or wrong.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "planning/pddl/model.hpp"
#include "server/mission/command_listener.hpp"
#include "server/mission/command_vocabulary.hpp"
#include "server/mission/mission_text.hpp"
#include "server/mission/world.hpp"
#include "server/mission/world_vocabulary.hpp"
#include "sim/speech/resampler.hpp"
#include "sim/speech/room_acoustics.hpp"
#include "sim/speech/spoken_number.hpp"
#include "sim/speech/synthesizer.hpp"

namespace {

using Clock = std::chrono::steady_clock;
using plansim::mission::CommandVocabulary;

const std::vector<std::string> sentences = {
    "Remind rooms 1, 3 and 5 that the exam ends in 15 minutes.",
    "Tell exam room 2 there are ten minutes left, then go back to the dock.",
    "Visit every room except room 4.",
    "Notify all rooms, room 3 first.",
    "Go to the lobby.",
    "Notify the students of room 2 that the exam ends in 45 minutes, then visit room 3, then go to the dock.",
    "Before going to the dock, remind room 2 that the exam ends in 10 minutes.",
    "Visit room 2 and room 1, then notify room 3 and room 4.",
};

double percentile(std::vector<double> v, double p) {
    std::sort(v.begin(), v.end());
    return v[std::min(v.size() - 1, static_cast<std::size_t>(p * static_cast<double>(v.size())))];
}

double ms_since(Clock::time_point start) {
    return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

// The numbers whose -teen and -ty forms differ in a nasal and a stress
// (docs/mission-text.md, "Spoken"): each said by three voices in two
// sentences, at three SNRs and in `draws` draws of the room's noise, and
// counted as heard right, refused, or heard as another number.
void hear_teens_and_tens(plansim::mission::CommandListener& listener, const CommandVocabulary& v,
                         const plansim::speech::Resampler& to_16k, int draws) {
    const std::vector<std::pair<std::string, std::string>> sentences = {
        {"remind room one that the exam ends in ", " minutes"},
        {"tell room one that there are ", " minutes left"}};
    for (const auto& [before, after] : sentences)
        for (const double snr : {10.0, 20.0, 40.0}) {
            int right = 0, refused = 0, wrong = 0;
            for (const char* name : {"en-us", "en-gb-x-rp", "en-us+m3"}) {
                const plansim::speech::Synthesizer voice({name, 175});
                for (int draw = 0; draw < draws; ++draw)
                    for (const int n : {13, 14, 15, 16, 17, 18, 19, 30, 40, 50, 60, 70, 80, 90}) {
                        const std::string said = before + plansim::speech::spoken_number(n) + after;
                        const auto audio = plansim::speech::RoomAcoustics{}.play(
                            to_16k(voice.synthesize(said)), {snr}, 100 + 400 * draw + n);
                        const auto typed = plansim::mission::understand_text(said, v);
                        try {
                            const auto m = plansim::mission::understand_text(listener.hear(audio).text, v);
                            ++(m.goals == typed.goals && m.minutes == typed.minutes ? right : wrong);
                        } catch (const plansim::mission::TextError&) {
                            ++refused;
                        }
                    }
            }
            std::printf(
                "\"%sN%s\", N in 13-19 and 30-90, %.0f dB (3 voices, %d draws): %d heard right, "
                "%d refused, %d wrong\n",
                before.c_str(), after.c_str(), snr, draws, right, refused, wrong);
        }
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"plansim-bench-text: reading missions from sentences, typed and spoken"};
    int repeat = 200, draws = 1;
    app.add_option("--repeat", repeat, "times each sentence is read")->check(CLI::PositiveNumber);
    app.add_option("--draws", draws, "draws of the room's noise for the -teen/-ty sweep")
        ->check(CLI::PositiveNumber);
    CLI11_PARSE(app, argc, argv);

    const auto world =
        plansim::mission::load_world(std::filesystem::path(PLANSIM_SOURCE_DIR) / "assets/worlds/campus");
    const auto model = plansim::pddl::load_model_files(world.domain->string(), world.problem->string());
    auto start = Clock::now();
    const CommandVocabulary v = plansim::mission::make_vocabulary(world, model.domain, model.problem);
    std::printf("vocabulary of the campus: %.2f ms\n", ms_since(start));

    std::vector<double> typed;
    for (int r = 0; r < repeat; ++r)
        for (const std::string& s : sentences) {
            start = Clock::now();
            plansim::mission::understand_text(s, v);
            typed.push_back(ms_since(start));
        }
    std::printf("typed: %zu readings, median %.3f ms, p90 %.3f ms, max %.3f ms (target < 5 ms)\n",
                typed.size(), percentile(typed, 0.5), percentile(typed, 0.9), percentile(typed, 1.0));

    start = Clock::now();
    plansim::mission::CommandListener listener(v);
    std::printf("listener (grammar + pocketsphinx): %.0f ms\n", ms_since(start));
    const plansim::speech::Synthesizer voice;
    const plansim::speech::Resampler to_16k(22050, plansim::speech::Recognizer::sample_rate);
    std::vector<double> heard;
    for (const char* said : {"go to the lobby", "visit every room except room four",
                             "tell exam room two that there are ten minutes left then go back to the dock",
                             // a -ty number before "minutes": aligned again, phone by phone
                             "remind exam room one that the exam ends in forty minutes"}) {
        const auto audio = plansim::speech::RoomAcoustics{}.play(to_16k(voice.synthesize(said)), {20.0}, 1);
        start = Clock::now();
        try {
            listener.hear(audio);
        } catch (const plansim::mission::TextError& e) {
            std::printf("  refused: %s\n", e.what());
        }
        heard.push_back(ms_since(start));
        std::printf("spoken %.1f s \"%s\": %.0f ms\n", audio.seconds(), said, heard.back());
    }
    hear_teens_and_tens(listener, v, to_16k, draws);
    return 0;
}
