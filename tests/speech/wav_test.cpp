#include "sim/speech/wav.hpp"

#include <unistd.h>

#include <gtest/gtest.h>

#include <fstream>

namespace speech = plansim::speech;

namespace {

std::filesystem::path scratch(const std::string& name) {
    return std::filesystem::temp_directory_path() /
           ("plansim-wav-test-" + std::to_string(getpid()) + "-" + name);
}

}  // namespace

TEST(Wav, WritesAndReadsBackPcm) {
    speech::Audio audio{16000, {0, 1, -1, 32767, -32768, 1234, -4321}};
    const auto path = scratch("a.wav");
    speech::write_wav(path, audio);
    EXPECT_EQ(std::filesystem::file_size(path), 44u + 2 * audio.samples.size());
    EXPECT_EQ(speech::read_wav(path), audio);
    std::filesystem::remove(path);
}

TEST(Wav, RejectsWhatIsNotA16BitMonoWav) {
    const auto path = scratch("bad.wav");
    std::ofstream(path) << "RIFF....WAVEjunk";
    try {
        speech::read_wav(path);
        FAIL() << "read a broken file";
    } catch (const std::runtime_error& e) {
        EXPECT_NE(std::string(e.what()).find(path.string()), std::string::npos) << e.what();
    }
    std::filesystem::remove(path);
    EXPECT_THROW(speech::read_wav(scratch("missing.wav")), std::runtime_error);
    EXPECT_THROW(speech::write_wav("/nonexistent-dir/x.wav", {16000, {1}}), std::runtime_error);
}
