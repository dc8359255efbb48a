// ROS map_server's map files, read as map_server reads them: MAP.yaml
// (image, resolution, origin [x, y, yaw], negate, occupied_thresh,
// free_thresh, mode trinary | scale | raw) and its image (PGM P5 or P2, 8 or
// 16 bits, comments in the header, or PNG), the image path relative to the
// YAML. Every cell is free, occupied or unknown; row 0 of the map is the
// image's bottom row, at the origin, as in map_server's OccupancyGrid.
#pragma once

#include <cstdint>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

namespace plansim::assets {

// What is wrong with a map, naming the file and the field.
class MapError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

enum class MapMode { trinary, scale, raw };
enum class CellState : std::uint8_t { free, occupied, unknown };

struct MapFile {
    std::filesystem::path image;                        // absolute: the YAML's folder joined with its `image`
    double resolution = 0;                              // metres per cell
    double origin_x = 0, origin_y = 0, origin_yaw = 0;  // the pose of cell (0, 0)'s lower-left corner
    bool negate = false;
    double occupied_thresh = 0.65, free_thresh = 0.196;
    MapMode mode = MapMode::trinary;
};

struct MapImage {
    MapFile file;
    int width = 0, height = 0;
    std::vector<CellState> cells;  // row-major, row 0 at the origin (the image's last row)

    CellState at(int x, int y) const { return cells[std::size_t(y) * std::size_t(width) + std::size_t(x)]; }
};

// The largest image read: a side and a cell count (a 20000 × 20000 map is
// refused before it is decoded).
constexpr int kMaxMapSide = 16384;
constexpr std::int64_t kMaxMapCells = 10000ll * 10000ll;

// Throws MapError naming the file, and the field or what is wrong with the image.
MapFile read_map_yaml(const std::filesystem::path& yaml);
MapImage load_map(const std::filesystem::path& yaml);

}  // namespace plansim::assets
