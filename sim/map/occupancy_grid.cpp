#include "sim/map/occupancy_grid.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <stdexcept>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace plansim::sim {
namespace {

using Point3 = std::array<double, 3>;

// Sutherland–Hodgman against one horizontal plane, keeping z >= h (keep_above)
// or z <= h.
std::vector<Point3> clip(const std::vector<Point3>& polygon, double h, bool keep_above) {
    std::vector<Point3> out;
    auto in = [&](const Point3& p) { return keep_above ? p[2] >= h : p[2] <= h; };
    for (std::size_t i = 0; i < polygon.size(); ++i) {
        const Point3& a = polygon[i];
        const Point3& b = polygon[(i + 1) % polygon.size()];
        if (in(a)) out.push_back(a);
        if (in(a) != in(b)) {
            const double t = (h - a[2]) / (b[2] - a[2]);
            out.push_back({a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1]), h});
        }
    }
    return out;
}

constexpr int subpixel_bits = 4;  // cv::fillPoly's fixed-point shift

// Where the line {y, z} (running along x) crosses the triangle, and +1 when
// it enters the solid there (the face looks towards -x), -1 when it leaves.
std::optional<std::pair<double, int>> crossing(const Point3& a, const Point3& b, const Point3& c, double y,
                                               double z) {
    const double e1[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]},
                 e2[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
    const double nx = e1[1] * e2[2] - e1[2] * e2[1];
    if (std::abs(nx) < 1e-12) return std::nullopt;  // the face runs along the line
    // Barycentric coordinates of (y, z) in the triangle projected onto the yz plane.
    const double py = y - a[1], pz = z - a[2];
    const double u = (py * e2[2] - pz * e2[1]) / nx, v = (e1[1] * pz - e1[2] * py) / nx;
    if (u < 0 || v < 0 || u + v > 1) return std::nullopt;
    return std::pair{a[0] + u * e1[0] + v * e2[0], nx < 0 ? 1 : -1};
}

// Fills the inside of closed meshes at height z, row by row: the winding
// number along each row says which cells lie within a solid (outlines alone
// leave a wall's inside free).
void fill_solids(const TriangleSoup& soup, double z, Vec2 min, double resolution, cv::Mat& image) {
    for (int row = 0; row < image.rows; ++row) {
        const double y = min.y + (row + 0.5) * resolution;
        std::vector<std::pair<double, int>> crossings;
        for (const auto& t : soup.triangles)
            if (auto x = crossing(soup.vertices[t[0]], soup.vertices[t[1]], soup.vertices[t[2]], y, z))
                crossings.push_back(*x);
        std::sort(crossings.begin(), crossings.end());
        int winding = 0;
        for (std::size_t i = 0; i + 1 < crossings.size(); ++i) {
            winding += crossings[i].second;
            if (winding == 0) continue;
            const int from = std::max(0, int(std::ceil((crossings[i].first - min.x) / resolution - 0.5)));
            const int to = std::min(image.cols - 1,
                                    int(std::floor((crossings[i + 1].first - min.x) / resolution - 0.5)));
            for (int col = from; col <= to; ++col) image.at<std::uint8_t>(row, col) = 255;
        }
    }
}

cv::Mat view(std::vector<std::uint8_t>& cells, int width, int height) {
    return cv::Mat(height, width, CV_8UC1, cells.data());
}

}  // namespace

OccupancyGrid::OccupancyGrid(Vec2 origin, double resolution, int width, int height)
    : origin_(origin),
      resolution_(resolution),
      width_(width),
      height_(height),
      cells_(std::size_t(width) * std::size_t(height), 0) {
    if (resolution <= 0 || width <= 0 || height <= 0)
        throw std::invalid_argument("occupancy grid: empty or bad resolution");
}

OccupancyGrid::OccupancyGrid(Vec2 origin, double resolution, int width, int height,
                             std::vector<std::uint8_t> cells)
    : OccupancyGrid(origin, resolution, width, height) {
    if (cells.size() != cells_.size())
        throw std::invalid_argument("an occupancy grid of " + std::to_string(width) + " x " +
                                    std::to_string(height) + " cells given " + std::to_string(cells.size()));
    cells_ = std::move(cells);
}

OccupancyGrid OccupancyGrid::slice(const TriangleSoup& soup, Vec2 min, Vec2 max, double resolution,
                                   double z_low, double z_high) {
    OccupancyGrid grid(min, resolution, int(std::ceil((max.x - min.x) / resolution)),
                       int(std::ceil((max.y - min.y) / resolution)));
    cv::Mat image = view(grid.cells_, grid.width_, grid.height_);
    const double scale = (1 << subpixel_bits) / resolution;
    for (const auto& t : soup.triangles) {
        std::vector<Point3> polygon{soup.vertices[t[0]], soup.vertices[t[1]], soup.vertices[t[2]]};
        polygon = clip(clip(polygon, z_low, true), z_high, false);
        if (polygon.empty()) continue;
        std::vector<cv::Point> pixels;
        for (const auto& p : polygon)
            pixels.emplace_back(int(std::lround((p[0] - min.x) * scale)),
                                int(std::lround((p[1] - min.y) * scale)));
        // A wall's vertical faces project to a line: fillPoly alone would miss them.
        cv::fillPoly(image, std::vector<std::vector<cv::Point>>{pixels}, 255, cv::LINE_8, subpixel_bits);
        cv::polylines(image, pixels, true, 255, 1, cv::LINE_8, subpixel_bits);
    }
    // Off the round numbers a mesh's edges sit on, so no row runs along an edge.
    fill_solids(soup, 0.5 * (z_low + z_high) + 1.234567e-4, min, resolution, image);
    return grid;
}

Cell OccupancyGrid::cell(Vec2 p) const {
    return {int(std::floor((p.x - origin_.x) / resolution_)),
            int(std::floor((p.y - origin_.y) / resolution_))};
}

Vec2 OccupancyGrid::centre(Cell c) const {
    return {origin_.x + (c.x + 0.5) * resolution_, origin_.y + (c.y + 0.5) * resolution_};
}

void OccupancyGrid::fill_rectangle(Pose2 centre, Vec2 size) {
    const double c = std::cos(centre.yaw), s = std::sin(centre.yaw);
    const double scale = (1 << subpixel_bits) / resolution_;
    std::vector<cv::Point> corners;
    for (const auto& [u, v] : {std::pair{-1, -1}, {1, -1}, {1, 1}, {-1, 1}}) {
        const double dx = u * size.x / 2, dy = v * size.y / 2;
        const double x = centre.x + c * dx - s * dy, y = centre.y + s * dx + c * dy;
        corners.emplace_back(int(std::lround((x - origin_.x) * scale)),
                             int(std::lround((y - origin_.y) * scale)));
    }
    cv::Mat image = view(cells_, width_, height_);
    cv::fillConvexPoly(image, corners, 255, cv::LINE_8, subpixel_bits);
}

OccupancyGrid OccupancyGrid::inflated(double radius) const {
    OccupancyGrid out = *this;
    cv::Mat occupied = view(out.cells_, width_, height_);
    cv::Mat free_mask;
    cv::compare(occupied, 0, free_mask, cv::CMP_EQ);
    cv::Mat distance;  // pixels to the nearest occupied cell's centre
    cv::distanceTransform(free_mask, distance, cv::DIST_L2, cv::DIST_MASK_PRECISE);
    const double limit = radius / resolution_;
    for (int y = 0; y < height_; ++y) {
        const float* d = distance.ptr<float>(y);
        for (int x = 0; x < width_; ++x)
            if (d[x] <= limit) out.cells_[out.index({x, y})] = 255;
    }
    return out;
}

void OccupancyGrid::write_png(const std::filesystem::path& file) const {
    auto copy = cells_;
    cv::Mat image;
    cv::flip(view(copy, width_, height_), image, 0);  // row 0 is south; images have north on top
    cv::bitwise_not(image, image);
    if (!cv::imwrite(file.string(), image)) throw std::runtime_error("cannot write map " + file.string());
}

}  // namespace plansim::sim
