// Real synthesis and recognition: espeak-ng, the room, pocketsphinx.
#include "sim/speech/speech_channel.hpp"

#include <unistd.h>

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <thread>

#include "sim/speech/wav.hpp"

namespace speech = plansim::speech;

// sphinxbase's JSGF lexer leaks a token (4 bytes) when the grammar has a
// syntax error, as SaysNothingItCannotSay's does on purpose. Read by
// LeakSanitizer in the sanitizer build; unused otherwise.
extern "C" const char* __lsan_default_suppressions() { return "leak:yylex\n"; }

namespace {

const std::vector<std::string> rooms = {"one", "two", "three", "four", "five"};

// The exam-reminder mission's five notifications; minutes without -teen/-ty
// look-alikes (thirteen/thirty, fifteen/fifty are confused).
const std::vector<speech::Message> mission = {
    {"one", 45}, {"two", 40}, {"three", 25}, {"four", 20}, {"five", 10}};

speech::SpeechChannel& channel() {
    static speech::SpeechChannel c(speech::MessageTemplate(speech::MessageTemplate::exam_reminder, rooms));
    return c;
}

}  // namespace

// At 10 dB a message is missed now and then (1 of 100 in the bench's sweep);
// from 12 dB up none was.
TEST(SpeechChannel, EveryMissionMessageIsHeardAt12DbAndAbove) {
    for (double snr : {30.0, 12.0}) {
        for (std::size_t i = 0; i < 2 * mission.size(); ++i) {
            const auto u = channel().say(mission[i % mission.size()], {snr}, i);
            EXPECT_TRUE(u.check.matched) << snr << " dB, " << u.text << ": " << u.check.reason;
            EXPECT_EQ(u.check.heard, mission[i % mission.size()]);
        }
    }
}

TEST(SpeechChannel, NothingIsHeardAtMinus2DbAndBelow) {
    for (double snr : {-2.0, -10.0}) {
        for (std::size_t i = 0; i < mission.size(); ++i) {
            const auto u = channel().say(mission[i], {snr}, 100 + i);
            EXPECT_FALSE(u.check.matched) << snr << " dB, heard \"" << u.transcript.text << "\"";
        }
    }
}

// The grammar hears what was said, not what was expected: a message with the
// wrong room or number is recognised as such and not accepted.
TEST(SpeechChannel, WrongRoomOrNumberIsNotAccepted) {
    const auto& t = channel().message_template();
    const speech::Synthesizer voice;
    const speech::Resampler to_16k(22050, speech::Recognizer::sample_rate);
    speech::Recognizer recognizer(t.jsgf(), t.vocabulary());
    const speech::Message expected{"one", 20};
    for (const speech::Message& said :
         std::vector<speech::Message>{{"two", 20}, {"one", 25}, {"one", 40}, {"four", 5}}) {
        const auto heard = speech::RoomAcoustics{}.play(to_16k(voice.synthesize(t.text(said))), {20.0}, 3);
        const auto transcript = recognizer.recognize(heard);
        const auto result = speech::MessageCheck{}.check(t, expected, transcript);
        EXPECT_FALSE(result.matched) << t.text(said) << ": " << result.reason;
        EXPECT_EQ(result.heard, said) << "heard \"" << transcript.text << "\"";
    }
}

TEST(SpeechChannel, SameSeedSameAudioAndTranscript) {
    const auto a = channel().say(mission[2], {6.0}, 77);
    const auto b = channel().say(mission[2], {6.0}, 77);
    EXPECT_EQ(a.spoken, b.spoken);
    EXPECT_EQ(a.heard, b.heard);
    EXPECT_EQ(a.transcript.text, b.transcript.text);
    EXPECT_EQ(a.transcript.score, b.transcript.score);
    EXPECT_NE(channel().say(mission[2], {6.0}, 78).heard, a.heard);
}

// Each word heard comes with its pronunciation's phones, and takes at least
// the model's least time for them: three states of a 10 ms frame a phone.
TEST(SpeechChannel, WordsHeardComeWithTheirPhones) {
    const auto u = channel().say(mission[4], {30.0}, 6);  // "... room five ... ten minutes"
    ASSERT_TRUE(u.check.matched) << u.transcript.text;
    int fives = 0;
    for (const speech::WordTiming& w : u.transcript.words) {
        EXPECT_FALSE(w.phones.empty()) << w.word;
        EXPECT_GE(w.end_s - w.start_s, w.phones.size() * 0.03 - 1e-9) << w.word;
        if (w.word != "five") continue;
        EXPECT_EQ(w.phones, (std::vector<std::string>{"F", "AY", "V"}));
        ++fives;
    }
    EXPECT_EQ(fives, 1) << u.transcript.text;
}

// A sentence heard, aligned again with one word spelled in phones: every unit
// comes back in order, each at least the model's 30 ms, and the recogniser
// listens with its own grammar afterwards.
TEST(SpeechChannel, AlignsWhatWasHeardWithAWordSpelledInPhones) {
    const auto& t = channel().message_template();
    speech::Recognizer recognizer(t.jsgf(), t.vocabulary());
    const auto u = channel().say(mission[4], {30.0}, 6);  // "... room five ... ten minutes"
    ASSERT_TRUE(u.check.matched) << u.transcript.text;
    std::vector<speech::AlignmentUnit> sequence;
    for (const speech::WordTiming& w : u.transcript.words) {
        if (w.word != "five") {
            sequence.push_back({w.word, false});
            continue;
        }
        for (const std::string& phone : w.phones) sequence.push_back({phone, true});
    }
    const std::vector<speech::WordTiming> aligned = recognizer.align(u.heard, sequence).words;
    ASSERT_EQ(aligned.size(), sequence.size());
    for (std::size_t i = 0; i < aligned.size(); ++i) {
        EXPECT_EQ(aligned[i].word, sequence[i].text);
        EXPECT_GE(aligned[i].end_s - aligned[i].start_s, 0.03 - 1e-9) << aligned[i].word;
        if (i == 0) continue;
        EXPECT_GE(aligned[i].start_s, aligned[i - 1].end_s - 1e-9) << aligned[i].word;
    }
    EXPECT_EQ(recognizer.recognize(u.heard).text, u.transcript.text);
    EXPECT_THROW(recognizer.align(u.heard, {{"zyxxyq", false}}), std::invalid_argument);
    EXPECT_THROW(recognizer.align(u.heard, {{"QQ", true}}), std::invalid_argument);
}

// pocketsphinx logs each search of each utterance at INFO; only its warnings
// and errors are kept, so that a listening server's log does not grow.
TEST(SpeechChannel, ListeningAddsNothingToTheRecognizerLog) {
    const auto& t = channel().message_template();
    speech::RecognizerOptions options;
    options.log_file =
        std::filesystem::temp_directory_path() / ("plansim-log-test-" + std::to_string(getpid()) + ".log");
    speech::Recognizer recognizer(t.jsgf(), t.vocabulary(), options);
    const auto u = channel().say(mission[4], {30.0}, 6);
    const auto before = std::filesystem::file_size(options.log_file);
    EXPECT_EQ(recognizer.recognize(u.heard).text, u.transcript.text);
    EXPECT_EQ(std::filesystem::file_size(options.log_file), before);
    std::ifstream log(options.log_file);
    for (std::string line; std::getline(log, line);) EXPECT_NE(line.rfind("INFO:", 0), 0u) << line;
    std::filesystem::remove(options.log_file);
}

TEST(SpeechChannel, ResultDoesNotDependOnWhatWasDecodedBefore) {
    const auto& t = channel().message_template();
    speech::Recognizer fresh(t.jsgf(), t.vocabulary());
    speech::Recognizer used(t.jsgf(), t.vocabulary());
    // Feed `used` a loud, a very noisy and a quiet utterance first.
    used.recognize(channel().say(mission[0], {30.0}, 1).heard);
    used.recognize(channel().say(mission[1], {-10.0}, 2).heard);
    used.recognize(
        speech::RoomAcoustics{0.4, -60.0, 300.0}.play(channel().say(mission[3], {20.0}, 3).heard, {20.0}, 4));
    for (double snr : {10.0, 6.0}) {
        const auto heard = channel().say(mission[4], {snr}, 5).heard;
        const auto a = fresh.recognize(heard);
        const auto b = used.recognize(heard);
        EXPECT_EQ(a.text, b.text) << snr << " dB";
        EXPECT_EQ(a.score, b.score) << snr << " dB";
    }
}

TEST(SpeechChannel, WritesArtifactsThatReadBack) {
    const auto u = channel().say(mission[0], {30.0}, 9);
    const auto dir =
        std::filesystem::temp_directory_path() / ("plansim-speech-test-" + std::to_string(getpid()));
    std::filesystem::create_directories(dir);
    speech::write_artifacts(u, dir, "wp1");
    EXPECT_EQ(speech::read_wav(dir / "wp1.spoken.wav"), u.spoken);
    EXPECT_EQ(speech::read_wav(dir / "wp1.heard.wav"), u.heard);
    EXPECT_EQ(u.heard.sample_rate, 16000);
    std::ifstream txt(dir / "wp1.txt");
    std::string first;
    std::getline(txt, first);
    EXPECT_EQ(first, "said: " + u.text);
    std::filesystem::remove_all(dir);
}

TEST(SpeechChannel, SaysNothingItCannotSay) {
    EXPECT_THROW(channel().say({"six", 10}, {30.0}, 1), std::invalid_argument);
    EXPECT_THROW(speech::Synthesizer({"en-us", 10}), std::invalid_argument);
    EXPECT_THROW(speech::Synthesizer({"no-such-voice", 150}), std::runtime_error);
    EXPECT_THROW(speech::Recognizer("#JSGF V1.0;\ngrammar g;\npublic <s> = zyxxyq;\n", {"zyxxyq"}),
                 std::runtime_error);
    EXPECT_THROW(speech::Recognizer("#JSGF V1.0;\ngrammar g;\npublic <s> = (;\n", {}), std::runtime_error);
}

// Two channels in two threads give what one channel gives alone.
TEST(SpeechChannel, ChannelsInParallelThreadsAgreeWithOneAlone) {
    const auto t = channel().message_template();
    std::vector<speech::Utterance> parallel(4);
    {
        std::vector<std::thread> threads;
        for (int k = 0; k < 2; ++k)
            threads.emplace_back([&, k] {
                speech::SpeechChannel own(t);
                for (int i = k; i < 4; i += 2) parallel[i] = own.say(mission[i], {12.0}, 50 + i);
            });
        for (auto& th : threads) th.join();
    }
    for (int i = 0; i < 4; ++i) {
        const auto alone = channel().say(mission[i], {12.0}, 50 + i);
        EXPECT_EQ(parallel[i].heard, alone.heard) << i;
        EXPECT_EQ(parallel[i].transcript.text, alone.transcript.text) << i;
        EXPECT_TRUE(parallel[i].check.matched) << parallel[i].check.reason;
    }
}
