// A 2-D occupancy grid of the floor: cell (ix, iy) covers
// [origin.x + ix·res, +res) × [origin.y + iy·res, +res). Sliced from the
// static meshes at the robot's height, then grown by the robot's radius
// (inflated) so a planner may treat the robot as a point.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <vector>

#include "sim/world/static_geometry.hpp"
#include "sim/world/world_spec.hpp"

namespace plansim::sim {

struct Cell {
    int x = 0, y = 0;
    friend bool operator==(const Cell&, const Cell&) = default;
};

class OccupancyGrid {
public:
    // All cells free.
    OccupancyGrid(Vec2 origin, double resolution, int width, int height);
    // These cells (row-major, row 0 at origin.y; 0 free, else occupied): a
    // map read from an image. Throws std::invalid_argument when the count is not width × height.
    OccupancyGrid(Vec2 origin, double resolution, int width, int height, std::vector<std::uint8_t> cells);

    // The cells that the triangles' parts between z_low and z_high cover,
    // seen from above, over the rectangle [min, max].
    static OccupancyGrid slice(const TriangleSoup& soup, Vec2 min, Vec2 max, double resolution, double z_low,
                               double z_high);

    int width() const { return width_; }
    int height() const { return height_; }
    double resolution() const { return resolution_; }
    Vec2 origin() const { return origin_; }

    bool inside(Cell c) const { return c.x >= 0 && c.y >= 0 && c.x < width_ && c.y < height_; }
    // Cells outside the grid count as occupied: the robot may not leave the map.
    bool occupied(Cell c) const { return !inside(c) || cells_[index(c)] != 0; }
    bool occupied(Vec2 p) const { return occupied(cell(p)); }
    Cell cell(Vec2 p) const;
    Vec2 centre(Cell c) const;

    // Marks a (rotated) rectangle occupied: a fault's box, a closed door.
    void fill_rectangle(Pose2 centre, Vec2 size);
    // This grid with every cell within `radius` of an occupied one occupied too.
    OccupancyGrid inflated(double radius) const;
    // Black occupied, white free, north up. Throws std::runtime_error when it cannot write.
    void write_png(const std::filesystem::path& file) const;

    const std::vector<std::uint8_t>& cells() const { return cells_; }

private:
    std::size_t index(Cell c) const { return std::size_t(c.y) * std::size_t(width_) + std::size_t(c.x); }

    Vec2 origin_;
    double resolution_;
    int width_, height_;
    std::vector<std::uint8_t> cells_;  // row-major, row 0 at origin.y; 0 free, 255 occupied
};

}  // namespace plansim::sim
