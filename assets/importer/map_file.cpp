#include "assets/importer/map_file.hpp"

#include <array>
#include <cmath>
#include <fstream>

#include <opencv2/imgcodecs.hpp>
#include <yaml-cpp/yaml.h>

namespace plansim::assets {
namespace {

std::string name_of(const std::filesystem::path& p) { return p.filename().string(); }

double number(const YAML::Node& node, const std::string& where) {
    try {
        const double v = node.as<double>();
        if (std::isfinite(v)) return v;
    } catch (const YAML::Exception&) {
    }
    throw MapError(where + ": must be a number");
}

double threshold(const YAML::Node& doc, const char* key, double fallback, const std::string& file) {
    if (!doc[key]) return fallback;
    const double v = number(doc[key], file + ": " + key);
    if (v < 0 || v > 1) throw MapError(file + ": " + key + ": must lie in [0, 1], not " + std::to_string(v));
    return v;
}

bool negate_of(const YAML::Node& node, const std::string& where) {
    if (!node) return false;
    const std::string text = node.as<std::string>();
    if (text == "0" || text == "false") return false;
    if (text == "1" || text == "true") return true;
    throw MapError(where + ": must be 0 or 1, not '" + text + "'");
}

MapMode mode_of(const YAML::Node& node, const std::string& where) {
    if (!node) return MapMode::trinary;
    const std::string text = node.as<std::string>();
    if (text == "trinary") return MapMode::trinary;
    if (text == "scale") return MapMode::scale;
    if (text == "raw") return MapMode::raw;
    throw MapError(where + ": must be trinary, scale or raw, not '" + text + "'");
}

struct ImageHeader {
    int width = 0, height = 0;
    double max_value = 255;  // what the brightest pixel reads
};

// A PGM header: magic, then width, height and maxval, with comments (from
// '#' to the end of the line) and any whitespace between.
ImageHeader pgm_header(std::istream& in, const std::string& file) {
    auto next = [&]() -> long {
        int c = in.get();
        while (c != EOF && (std::isspace(c) || c == '#')) {
            if (c == '#')
                while (c != EOF && c != '\n') c = in.get();
            c = in.get();
        }
        long v = 0;
        if (!std::isdigit(c)) throw MapError(file + ": a PGM header that is cut short or not a number");
        while (c != EOF && std::isdigit(c)) {
            v = v * 10 + (c - '0');
            if (v > 1'000'000) throw MapError(file + ": a PGM header number out of range");
            c = in.get();
        }
        return v;
    };
    ImageHeader h;
    h.width = int(next());
    h.height = int(next());
    h.max_value = double(next());
    if (h.max_value < 1 || h.max_value > 65535) throw MapError(file + ": PGM maxval must lie in [1, 65535]");
    return h;
}

// The image's size and depth from its first bytes, before it is decoded.
ImageHeader read_header(const std::filesystem::path& image) {
    const std::string file = name_of(image);
    std::ifstream in(image, std::ios::binary);
    if (!in) throw MapError(file + ": the map's image cannot be read");
    std::array<unsigned char, 26> b{};
    in.read(reinterpret_cast<char*>(b.data()), 2);
    if (b[0] == 'P' && (b[1] == '5' || b[1] == '2')) return pgm_header(in, file);
    in.read(reinterpret_cast<char*>(b.data()) + 2, 24);
    static const unsigned char png[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
    if (in.gcount() == 24 && std::equal(png, png + 8, b.begin())) {
        auto be32 = [&](int at) { return (b[at] << 24) | (b[at + 1] << 16) | (b[at + 2] << 8) | b[at + 3]; };
        return {be32(16), be32(20), b[24] == 16 ? 65535.0 : 255.0};
    }
    throw MapError(file + ": not a PGM (P5 or P2) or PNG image");
}

void check_size(const ImageHeader& h, const std::string& file) {
    if (h.width <= 0 || h.height <= 0) throw MapError(file + ": the image has no pixels");
    if (h.width > kMaxMapSide || h.height > kMaxMapSide || std::int64_t(h.width) * h.height > kMaxMapCells)
        throw MapError(file + ": " + std::to_string(h.width) + " x " + std::to_string(h.height) +
                       " pixels is over the limit of " + std::to_string(kMaxMapSide) + " a side and " +
                       std::to_string(kMaxMapCells) + " cells");
}

// What map_server makes of one pixel's lightness (0 black .. 1 white).
CellState classify(double lightness, double alpha, const MapFile& m) {
    if (m.negate) lightness = 1 - lightness;
    if (m.mode == MapMode::raw) {  // the value is the occupancy in percent; above 100, unknown
        const double value = std::round(lightness * 255);
        if (value > 100) return CellState::unknown;
        return value >= m.occupied_thresh * 100 ? CellState::occupied : CellState::free;
    }
    if (m.mode == MapMode::scale && alpha == 0) return CellState::unknown;
    const double occupancy = 1 - lightness;
    if (occupancy > m.occupied_thresh) return CellState::occupied;
    if (occupancy < m.free_thresh) return CellState::free;
    return CellState::unknown;  // trinary's unknown, or scale's in-between: an obstacle to navigation
}

}  // namespace

MapFile read_map_yaml(const std::filesystem::path& yaml) {
    const std::string file = name_of(yaml);
    YAML::Node doc;
    try {
        doc = YAML::LoadFile(yaml.string());
    } catch (const YAML::BadFile&) {
        throw MapError(file + ": cannot be read");
    } catch (const YAML::Exception& e) {
        throw MapError(file + ": not YAML: " + e.msg + " (line " + std::to_string(e.mark.line + 1) + ")");
    }
    if (!doc.IsMap()) throw MapError(file + ": must be a YAML mapping (image, resolution, origin, ...)");
    for (const char* key : {"image", "resolution", "origin"})
        if (!doc[key]) throw MapError(file + ": " + key + ": missing");
    MapFile m;
    m.image = yaml.parent_path() / doc["image"].as<std::string>();
    m.resolution = number(doc["resolution"], file + ": resolution");
    if (m.resolution <= 0) throw MapError(file + ": resolution: must be more than 0 metres per cell");
    const YAML::Node origin = doc["origin"];
    if (!origin.IsSequence() || origin.size() != 3) throw MapError(file + ": origin: must be [x, y, yaw]");
    m.origin_x = number(origin[0], file + ": origin[0]");
    m.origin_y = number(origin[1], file + ": origin[1]");
    m.origin_yaw = number(origin[2], file + ": origin[2]");
    m.negate = negate_of(doc["negate"], file + ": negate");
    m.occupied_thresh = threshold(doc, "occupied_thresh", m.occupied_thresh, file);
    m.free_thresh = threshold(doc, "free_thresh", m.free_thresh, file);
    if (m.free_thresh >= m.occupied_thresh)
        throw MapError(file + ": free_thresh must be below occupied_thresh");
    m.mode = mode_of(doc["mode"], file + ": mode");
    return m;
}

MapImage load_map(const std::filesystem::path& yaml) {
    MapImage map;
    map.file = read_map_yaml(yaml);
    const std::string file = name_of(map.file.image);
    if (!std::filesystem::is_regular_file(map.file.image))
        throw MapError(name_of(yaml) + ": image: " + file + " does not exist");
    const ImageHeader header = read_header(map.file.image);
    check_size(header, file);
    const cv::Mat image = cv::imread(map.file.image.string(), cv::IMREAD_UNCHANGED);
    if (image.empty()) throw MapError(file + ": the image cannot be decoded");
    const double max_value = image.depth() == CV_16U ? header.max_value : std::min(header.max_value, 255.0);
    map.width = image.cols;
    map.height = image.rows;
    map.cells.resize(std::size_t(map.width) * std::size_t(map.height));
    const int channels = image.channels();
    const int colours = channels >= 3 ? 3 : 1;  // alpha is not a colour
    for (int r = 0; r < image.rows; ++r) {
        const int row = map.height - 1 - r;  // map_server: the image's top row is the map's last
        for (int c = 0; c < image.cols; ++c) {
            double sum = 0, alpha = 1;
            for (int k = 0; k < colours; ++k)
                sum += image.depth() == CV_16U ? image.ptr<std::uint16_t>(r)[c * channels + k]
                                               : image.ptr<std::uint8_t>(r)[c * channels + k];
            if (channels == 4)
                alpha = image.depth() == CV_16U ? image.ptr<std::uint16_t>(r)[c * 4 + 3]
                                                : image.ptr<std::uint8_t>(r)[c * 4 + 3];
            const double lightness = std::min(1.0, sum / colours / max_value);
            map.cells[std::size_t(row) * std::size_t(map.width) + std::size_t(c)] =
                classify(lightness, alpha, map.file);
        }
    }
    return map;
}

}  // namespace plansim::assets
