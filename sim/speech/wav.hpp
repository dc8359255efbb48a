#pragma once
// RIFF/WAVE files, 16-bit PCM mono: the mission's audio artifacts.
#include <filesystem>
#include <string>
#include <string_view>

#include "sim/speech/audio.hpp"

namespace plansim::speech {

// Throws std::runtime_error naming the file when it cannot be written.
void write_wav(const std::filesystem::path& path, const Audio& audio);

// Reads back what write_wav writes (16-bit PCM, mono). Throws
// std::runtime_error naming the file and what is wrong with it.
Audio read_wav(const std::filesystem::path& path);
// A WAV file's bytes (an upload): 16-bit PCM, mono or stereo (mixed to mono),
// any rate. Throws std::runtime_error starting with `name` saying what is wrong.
Audio parse_wav(std::string_view bytes, const std::string& name);

}  // namespace plansim::speech
