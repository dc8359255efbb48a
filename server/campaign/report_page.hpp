// A campaign report drawn: four SVG plots (success rate per variant with its
// Wilson interval, the sim-duration distribution per variant, the
// goals-achieved histogram, the re-plan causes) and one self-contained HTML
// page holding them inline with the report's tables.
// SVG, written by hand: the plots are bars, whiskers and dots, a few hundred
// lines of text with no library to add; they stay sharp at any zoom, embed
// in the page as they are (no base64 images, nothing fetched), and a test can
// read them. OpenCV could draw PNGs, but with its Hershey fonts and a raster
// a person has to squint at.
#pragma once

#include <map>
#include <string>

#include <nlohmann/json.hpp>

namespace plansim::campaign {

// The plots' names, in the order the page shows them.
inline constexpr const char* kPlotNames[] = {"success_rate", "sim_duration", "goals_achieved",
                                             "replan_causes"};

// One plot of a report (build_report's JSON) as an SVG document; throws
// std::out_of_range for a name not in kPlotNames.
std::string plot_svg(const nlohmann::json& report, const std::string& name);

// The page: no script, no style sheet or image fetched.
std::string report_html(const nlohmann::json& report);

}  // namespace plansim::campaign
