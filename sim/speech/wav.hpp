#pragma once
// RIFF/WAVE files, 16-bit PCM mono: the mission's audio artifacts.
#include <filesystem>

#include "sim/speech/audio.hpp"

namespace plansim::speech {

// Throws std::runtime_error naming the file when it cannot be written.
void write_wav(const std::filesystem::path& path, const Audio& audio);

// Reads back what write_wav writes (16-bit PCM, mono). Throws
// std::runtime_error naming the file and what is wrong with it.
Audio read_wav(const std::filesystem::path& path);

}  // namespace plansim::speech
