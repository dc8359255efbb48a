#include "planning/scenario/exam_reminder.hpp"

#include <cmath>
#include <random>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "planning/pddl/printer.hpp"

namespace plansim::scenario {
namespace {

// The campus: a main corridor along y = 0 through the lobby (0, 0), a
// building corridor every kBuildingSpacing metres along it, and up to
// kRoomsPerBuilding rooms a building, alternating sides, kRoomSpacing apart.
constexpr int kRoomsPerBuilding = 8;
constexpr double kBuildingSpacing = 24.0;
constexpr double kRoomSpacing = 7.0;
constexpr double kFirstRoom = 5.0;  // from the main corridor to the first door
constexpr double kSpeed = 0.2;      // m/s, as the shipped distance problem (TurtleBot3 Burger)

struct Door {
    double x = 0.0, y = 0.0;
    int building = -1;  // -1: the lobby, on the main corridor
};

// mt19937_64's output sequence is fixed by the standard, unlike the library's
// distributions, so the layout is the same with every compiler.
double jitter(std::mt19937_64& rng, double span) {
    const double u = static_cast<double>(rng() >> 11) * 0x1.0p-53;  // [0, 1)
    return std::round(u * span * 2.0) / 2.0;                        // half metres keep the numbers short
}

std::vector<Door> campus(int rooms, uint64_t seed) {
    std::mt19937_64 rng(seed);
    const int buildings = (rooms + kRoomsPerBuilding - 1) / kRoomsPerBuilding;
    std::vector<double> corridor_x;
    for (int b = 0; b < buildings; ++b)
        corridor_x.push_back((b - (buildings - 1) / 2.0) * kBuildingSpacing + jitter(rng, 6.0) - 3.0);
    std::vector<Door> doors{Door{}};
    for (int r = 0; r < rooms; ++r) {
        const int b = r / kRoomsPerBuilding, k = r % kRoomsPerBuilding;
        const double side = k % 2 == 0 ? 1.0 : -1.0;
        // The jitter (under 2 m) stays below kRoomSpacing, so no two doors meet.
        const double depth = kFirstRoom + kRoomSpacing * (k / 2) + jitter(rng, 2.0);
        doors.push_back({corridor_x[b], side * depth, b});
    }
    return doors;
}

// The corridor walk: along one building's corridor, or out to the main
// corridor, along it and in again.
double walk(const Door& a, const Door& b) {
    if (a.building >= 0 && a.building == b.building) return std::abs(a.y - b.y);
    return std::abs(a.y) + std::abs(a.x - b.x) + std::abs(b.y);
}

std::string wp(int i) { return "wp" + std::to_string(i); }

void write_header(std::ostringstream& out, int rooms, bool distance, uint64_t seed,
                  const std::vector<Door>& doors) {
    out << ";; The exam-reminder mission with " << rooms << " rooms, generated: kenny starts in\n"
        << ";; the lobby (wp0) and must remind rooms wp1..wp" << rooms << ".\n";
    if (!distance) {
        out << ";; Every waypoint is connected to every other one.\n";
        return;
    }
    out << ";; Campus layout of seed " << seed << " (metres; a distance is the corridor walk):\n";
    for (size_t i = 0; i < doors.size(); ++i)
        out << ";;   " << wp(static_cast<int>(i)) << " (" << pddl::format_number(doors[i].x) << ", "
            << pddl::format_number(doors[i].y) << ")\n";
}

void write_objects(std::ostringstream& out, int waypoints) {
    out << "  (:objects\n   ";
    for (int i = 0; i < waypoints; ++i) out << ' ' << wp(i);
    out << " - waypoint\n    kenny - robot)\n";
}

void write_init(std::ostringstream& out, bool distance, const std::vector<Door>& doors) {
    const int n = static_cast<int>(doors.size());
    out << "  (:init\n    (robot_at kenny wp0)\n";
    if (distance) out << "    (= (speed kenny) " << pddl::format_number(kSpeed) << ")\n";
    for (int i = 0; i < n; ++i) {
        out << "   ";
        for (int j = 0; j < n; ++j)
            if (i != j) out << " (connected " << wp(i) << ' ' << wp(j) << ')';
        out << '\n';
    }
    for (int i = 0; distance && i < n; ++i) {
        out << "   ";
        for (int j = 0; j < n; ++j)
            if (i != j)
                out << " (= (distance " << wp(i) << ' ' << wp(j) << ") "
                    << pddl::format_number(walk(doors[i], doors[j])) << ')';
        out << '\n';
    }
    out << "  )\n";
}

}  // namespace

std::string exam_reminder_problem(int rooms, bool distance_variant, uint64_t seed) {
    if (rooms < 1) throw std::invalid_argument("exam_reminder_problem: rooms must be at least 1");
    const std::vector<Door> doors = distance_variant ? campus(rooms, seed) : std::vector<Door>(rooms + 1);
    std::ostringstream out;
    write_header(out, rooms, distance_variant, seed, doors);
    out << "(define (problem exam_reminder" << (distance_variant ? "_distance_" : "_") << rooms
        << "_rooms)\n  (:domain " << (distance_variant ? "exam_reminder_distance" : "exam_reminder") << ")\n";
    write_objects(out, rooms + 1);
    write_init(out, distance_variant, doors);
    out << "  (:goal (and";
    for (int r = 1; r <= rooms; ++r) out << "\n    (notified " << wp(r) << ')';
    out << "))\n  (:metric minimize (total-time)))\n";
    return out.str();
}

}  // namespace plansim::scenario
