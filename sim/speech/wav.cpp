#include "sim/speech/wav.hpp"

#include <array>
#include <cstring>
#include <fstream>
#include <stdexcept>
#include <string>
#include <string_view>

namespace plansim::speech {
namespace {

// WAV is little-endian whatever the host is: write byte by byte.
void put_u32(std::ofstream& out, std::uint32_t v) {
    for (int i = 0; i < 4; ++i) out.put(static_cast<char>((v >> (8 * i)) & 0xff));
}
void put_u16(std::ofstream& out, std::uint16_t v) {
    out.put(static_cast<char>(v & 0xff));
    out.put(static_cast<char>(v >> 8));
}

std::uint32_t get_u32(const unsigned char* p) {
    return p[0] | (p[1] << 8) | (p[2] << 16) | (static_cast<std::uint32_t>(p[3]) << 24);
}
std::uint16_t get_u16(const unsigned char* p) { return static_cast<std::uint16_t>(p[0] | (p[1] << 8)); }

[[noreturn]] void bad_wav(const std::filesystem::path& path, const std::string& why) {
    throw std::runtime_error(path.string() + ": " + why);
}
[[noreturn]] void bad_wav(const std::string& name, const std::string& why) {
    throw std::runtime_error(name + ": " + why);
}

}  // namespace

void write_wav(const std::filesystem::path& path, const Audio& audio) {
    if (audio.sample_rate <= 0) bad_wav(path, "cannot write audio without a sample rate");
    std::ofstream out(path, std::ios::binary);
    if (!out) bad_wav(path, "cannot open for writing");
    const auto data_bytes = static_cast<std::uint32_t>(audio.samples.size() * 2);
    out.write("RIFF", 4);
    put_u32(out, 36 + data_bytes);
    out.write("WAVEfmt ", 8);
    put_u32(out, 16);  // PCM format chunk size
    put_u16(out, 1);   // PCM
    put_u16(out, 1);   // mono
    put_u32(out, static_cast<std::uint32_t>(audio.sample_rate));
    put_u32(out, static_cast<std::uint32_t>(audio.sample_rate) * 2);  // bytes per second
    put_u16(out, 2);                                                  // bytes per frame
    put_u16(out, 16);                                                 // bits per sample
    out.write("data", 4);
    put_u32(out, data_bytes);
    for (std::int16_t s : audio.samples) put_u16(out, static_cast<std::uint16_t>(s));
    if (!out) bad_wav(path, "write failed");
}

Audio read_wav(const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) bad_wav(path, "cannot open for reading");
    const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    return parse_wav(bytes, path.string());
}

Audio parse_wav(std::string_view bytes, const std::string& name) {
    const auto* p = reinterpret_cast<const unsigned char*>(bytes.data());
    if (bytes.size() < 12 || std::memcmp(p, "RIFF", 4) != 0 || std::memcmp(p + 8, "WAVE", 4) != 0)
        bad_wav(name, "not a RIFF/WAVE file");
    Audio audio;
    int channels = 0;
    std::size_t at = 12;
    while (at + 8 <= bytes.size()) {
        const std::string id(bytes.substr(at, 4));
        const std::uint32_t size = get_u32(p + at + 4);
        const std::size_t body = at + 8;
        if (body + size > bytes.size()) bad_wav(name, "chunk '" + id + "' runs past the end of the file");
        if (id == "fmt ") {
            if (size < 16) bad_wav(name, "format chunk too short");
            if (get_u16(p + body) != 1) bad_wav(name, "not PCM");
            channels = get_u16(p + body + 2);
            if (channels != 1 && channels != 2) bad_wav(name, "not mono or stereo");
            if (get_u16(p + body + 14) != 16) bad_wav(name, "not 16 bits per sample");
            audio.sample_rate = static_cast<int>(get_u32(p + body + 4));
            if (audio.sample_rate <= 0) bad_wav(name, "no sample rate");
        } else if (id == "data") {
            if (channels == 0) bad_wav(name, "data chunk before the format chunk");
            // Stereo is heard as one microphone: the channels' mean.
            audio.samples.resize(size / (2 * channels));
            for (std::size_t i = 0; i < audio.samples.size(); ++i) {
                int sum = 0;
                for (int c = 0; c < channels; ++c)
                    sum += static_cast<std::int16_t>(get_u16(p + body + 2 * (channels * i + c)));
                audio.samples[i] = static_cast<std::int16_t>(sum / channels);
            }
            return audio;
        }
        at = body + size + (size & 1);  // chunks are padded to an even size
    }
    bad_wav(name, "no data chunk");
}

}  // namespace plansim::speech
