#include "server/campaign/report_page.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace plansim::campaign {
namespace {

using nlohmann::json;

constexpr const char* kColours[] = {"#4e79a7", "#f28e2b", "#59a14f", "#e15759", "#76b7b2", "#edc948"};
const char* colour(std::size_t i) { return kColours[i % std::size(kColours)]; }

std::string escape(const std::string& s) {
    std::string out;
    for (char c : s) {
        switch (c) {
            case '&': out += "&amp;"; break;
            case '<': out += "&lt;"; break;
            case '>': out += "&gt;"; break;
            case '"': out += "&quot;"; break;
            default: out += c;
        }
    }
    return out;
}

std::string num(double v, int digits = 1) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.*f", digits, v);
    return buf;
}

// An SVG canvas with a plot area [left, right] x [top, bottom] in pixels.
class Svg {
public:
    Svg(int width, int height, const std::string& title) : width_(width), height_(height) {
        out_ << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << width << "\" height=\"" << height
             << "\" viewBox=\"0 0 " << width << ' ' << height
             << "\" font-family=\"sans-serif\" font-size=\"12\">"
             << "<title>" << escape(title) << "</title><rect width=\"100%\" height=\"100%\" fill=\"white\"/>";
        text(width / 2.0, 18, title, "middle", 14);
    }
    void rect(double x, double y, double w, double h, const char* fill) {
        out_ << "<rect x=\"" << num(x) << "\" y=\"" << num(y) << "\" width=\"" << num(std::max(0.0, w))
             << "\" height=\"" << num(std::max(0.0, h)) << "\" fill=\"" << fill << "\"/>";
    }
    void line(double x1, double y1, double x2, double y2, const char* stroke = "#333", double width = 1) {
        out_ << "<line x1=\"" << num(x1) << "\" y1=\"" << num(y1) << "\" x2=\"" << num(x2) << "\" y2=\""
             << num(y2) << "\" stroke=\"" << stroke << "\" stroke-width=\"" << num(width) << "\"/>";
    }
    void dot(double x, double y, const char* fill) {
        out_ << "<circle cx=\"" << num(x) << "\" cy=\"" << num(y) << "\" r=\"2.5\" fill=\"" << fill
             << "\" fill-opacity=\"0.6\"/>";
    }
    void text(double x, double y, const std::string& s, const char* anchor = "middle", int size = 12) {
        out_ << "<text x=\"" << num(x) << "\" y=\"" << num(y) << "\" text-anchor=\"" << anchor
             << "\" font-size=\"" << size << "\">" << escape(s) << "</text>";
    }
    // A vertical axis from lo to hi over [top, bottom] at x, with 5 ticks.
    void y_axis(double x, double top, double bottom, double lo, double hi, const std::string& label) {
        line(x, top, x, bottom);
        for (int i = 0; i <= 4; ++i) {
            const double v = lo + (hi - lo) * i / 4, y = bottom - (bottom - top) * i / 4;
            line(x - 4, y, x, y);
            text(x - 6, y + 4, num(v, hi - lo < 5 ? 2 : 0), "end", 10);
        }
        out_ << "<text transform=\"translate(14 " << num((top + bottom) / 2)
             << ") rotate(-90)\" text-anchor=\"middle\">" << escape(label) << "</text>";
    }
    std::string done() { return out_.str() + "</svg>"; }
    int width() const { return width_; }
    int height() const { return height_; }

private:
    int width_, height_;
    std::ostringstream out_;
};

constexpr double kTop = 40, kLeft = 60, kBottom = 50;

std::string success_rate(const json& report) {
    const json& vs = report["variants"];
    Svg svg(std::max<int>(320, 120 * vs.size() + 80), 300, "Missions succeeded (Wilson 95 % interval)");
    const double bottom = svg.height() - kBottom,
                 slot = (svg.width() - kLeft - 20.0) / std::max<std::size_t>(1, vs.size());
    svg.y_axis(kLeft, kTop, bottom, 0, 1, "share of missions");
    auto y = [&](double v) { return bottom - (bottom - kTop) * v; };
    for (std::size_t i = 0; i < vs.size(); ++i) {
        const json& s = vs[i]["succeeded"];
        const double cx = kLeft + slot * (i + 0.5), rate = s["rate"];
        svg.rect(cx - slot * 0.3, y(rate), slot * 0.6, bottom - y(rate), colour(i));
        const double lo = s["ci95"][0], hi = s["ci95"][1];
        svg.line(cx, y(lo), cx, y(hi), "#000", 1.5);
        svg.line(cx - 8, y(lo), cx + 8, y(lo), "#000", 1.5);
        svg.line(cx - 8, y(hi), cx + 8, y(hi), "#000", 1.5);
        svg.text(cx, bottom + 16, vs[i]["name"].get<std::string>());
        svg.text(
            cx, bottom + 32,
            std::to_string(s["count"].get<int>()) + " of " + std::to_string(vs[i]["missions"].get<int>()),
            "middle", 10);
    }
    return svg.done();
}

std::string sim_duration(const json& report) {
    const json& vs = report["variants"];
    double hi = 1.5;
    for (const json& v : vs)
        for (double r : v["sim_duration"]["relative"]) hi = std::max(hi, r);
    hi = std::ceil(hi * 2) / 2;
    Svg svg(std::max<int>(320, 120 * vs.size() + 80), 300, "Sim duration over the fault-free run");
    const double bottom = svg.height() - kBottom,
                 slot = (svg.width() - kLeft - 20.0) / std::max<std::size_t>(1, vs.size());
    svg.y_axis(kLeft, kTop, bottom, 0, hi, "x fault-free duration");
    auto y = [&](double v) { return bottom - (bottom - kTop) * v / hi; };
    svg.line(kLeft, y(1), svg.width() - 20.0, y(1), "#bbb");
    for (std::size_t i = 0; i < vs.size(); ++i) {
        const json& d = vs[i]["sim_duration"];
        const double cx = kLeft + slot * (i + 0.5);
        std::size_t k = 0;
        for (double r : d["relative"]) {
            // A fixed spread (golden-ratio steps), so the same report draws the same plot.
            const double jitter = std::fmod(k++ * 0.618034, 1.0) - 0.5;
            svg.dot(cx + jitter * slot * 0.5, y(r), colour(i));
        }
        if (!d["median_relative"].is_null()) {
            svg.line(cx - slot * 0.35, y(d["median_relative"]), cx + slot * 0.35, y(d["median_relative"]),
                     "#000", 2);
            svg.line(cx - slot * 0.2, y(d["p90_relative"]), cx + slot * 0.2, y(d["p90_relative"]), "#000", 1);
        }
        svg.text(cx, bottom + 16, vs[i]["name"].get<std::string>());
    }
    svg.text(svg.width() / 2.0, svg.height() - 8, "thick line: median; thin: p90", "middle", 10);
    return svg.done();
}

std::string goals_achieved(const json& report) {
    const json& vs = report["variants"];
    int max_goals = 0, max_missions = 1;
    for (const json& v : vs)
        for (const json& h : v["goals_histogram"]) {
            max_goals = std::max(max_goals, h["goals"].get<int>());
            max_missions = std::max(max_missions, h["missions"].get<int>());
        }
    Svg svg(std::max<int>(360, 60 * (max_goals + 1) * std::max<std::size_t>(1, vs.size()) / 2 + 120), 300,
            "Goals achieved per mission");
    const double bottom = svg.height() - kBottom, slot = (svg.width() - kLeft - 20.0) / (max_goals + 1);
    const double bar = slot * 0.8 / std::max<std::size_t>(1, vs.size());
    svg.y_axis(kLeft, kTop, bottom, 0, max_missions, "missions");
    for (int g = 0; g <= max_goals; ++g) svg.text(kLeft + slot * (g + 0.5), bottom + 16, std::to_string(g));
    for (std::size_t i = 0; i < vs.size(); ++i) {
        for (const json& h : vs[i]["goals_histogram"]) {
            const double x = kLeft + slot * (h["goals"].get<int>() + 0.1) + bar * i;
            const double hgt = (bottom - kTop) * h["missions"].get<double>() / max_missions;
            svg.rect(x, bottom - hgt, bar, hgt, colour(i));
        }
        svg.rect(kLeft + 10 + 110 * i, svg.height() - 18, 10, 10, colour(i));
        svg.text(kLeft + 24 + 110 * i, svg.height() - 9, vs[i]["name"].get<std::string>(), "start", 10);
    }
    return svg.done();
}

std::string replan_causes(const json& report) {
    const json& vs = report["variants"];
    // The causes over all variants, most frequent first, at most eight.
    std::vector<std::pair<std::string, int>> causes;
    for (const json& v : vs)
        for (const json& c : v["replan_causes"]) {
            auto it = std::find_if(causes.begin(), causes.end(),
                                   [&](const auto& p) { return p.first == c["cause"]; });
            if (it == causes.end())
                causes.emplace_back(c["cause"], c["count"].get<int>());
            else
                it->second += c["count"].get<int>();
        }
    std::stable_sort(causes.begin(), causes.end(),
                     [](const auto& a, const auto& b) { return a.second > b.second; });
    if (causes.size() > 8) causes.resize(8);
    const double row = 18.0 * std::max<std::size_t>(1, vs.size()) + 26;
    Svg svg(720, static_cast<int>(kTop + row * std::max<std::size_t>(1, causes.size()) + 30),
            "Re-plans by cause");
    if (causes.empty()) svg.text(360, kTop + 20, "no re-plans");
    int most = 1;
    for (const json& v : vs)
        for (const json& c : v["replan_causes"]) most = std::max(most, c["count"].get<int>());
    for (std::size_t k = 0; k < causes.size(); ++k) {
        const double y0 = kTop + row * k;
        std::string label = causes[k].first;
        if (label.size() > 110) label = label.substr(0, 107) + "...";
        svg.text(10, y0 + 12, label, "start", 11);
        for (std::size_t i = 0; i < vs.size(); ++i) {
            int n = 0;
            for (const json& c : vs[i]["replan_causes"])
                if (c["cause"] == causes[k].first) n = c["count"];
            const double w = 560.0 * n / most;
            svg.rect(110, y0 + 18 + 18 * i, w, 14, colour(i));
            svg.text(106, y0 + 29 + 18 * i, vs[i]["name"].get<std::string>(), "end", 10);
            svg.text(114 + w, y0 + 29 + 18 * i, std::to_string(n), "start", 10);
        }
    }
    return svg.done();
}

std::string cell(const json& v) {
    return v.is_null() ? "&ndash;" : escape(v.is_number_float() ? num(v, 2) : v.dump());
}

std::string rate_cell(const json& r) {
    return std::to_string(r["count"].get<int>()) + " (" + num(100 * r["rate"].get<double>(), 0) + " %, " +
           num(100 * r["ci95"][0].get<double>(), 0) + "&ndash;" + num(100 * r["ci95"][1].get<double>(), 0) +
           " %)";
}

std::string mean_cell(const json& m) {
    if (m["mean"].is_null()) return "&ndash;";
    return num(m["mean"], 2) + " [" + num(m["ci95"][0], 2) + ", " + num(m["ci95"][1], 2) + "]";
}

}  // namespace

std::string plot_svg(const nlohmann::json& report, const std::string& name) {
    if (name == "success_rate") return success_rate(report);
    if (name == "sim_duration") return sim_duration(report);
    if (name == "goals_achieved") return goals_achieved(report);
    if (name == "replan_causes") return replan_causes(report);
    throw std::out_of_range("no plot named " + name);
}

std::string report_html(const nlohmann::json& report) {
    std::ostringstream out;
    const std::string name = report.value("campaign", "campaign");
    out << "<!DOCTYPE html><html lang=\"en\"><head><meta charset=\"utf-8\"><title>Campaign " << escape(name)
        << "</"
           "title><style>body{font-family:sans-serif;margin:2em;max-width:70em}table{border-collapse:"
           "collapse}"
           "td,th{border:1px solid #ccc;padding:4px "
           "8px;text-align:right}th:first-child,td:first-child{text-align:left}"
           "figure{display:inline-block;margin:1em}</style></head><body>"
        << "<h1>Campaign " << escape(name) << "</h1><p>" << report["finished"].get<int>() << " of "
        << report["missions"].get<int>() << " missions finished; campaign seed " << report["seed"].dump()
        << ". Intervals: " << escape(report.value("intervals", "")) << ".</p>";
    out << "<table><tr><th>variant</th><th>missions</th><th>succeeded</th><th>partially "
           "succeeded</th><th>failed</th>"
           "<th>goals achieved / mission</th><th>re-plans / mission</th><th>sim duration median / p90 (x "
           "fault-free)</th>"
           "<th>wall time (s)</th></tr>";
    for (const json& v : report["variants"]) {
        const json& d = v["sim_duration"];
        out << "<tr><td>" << escape(v["name"]) << "</td><td>" << v["missions"].get<int>() << "</td><td>"
            << rate_cell(v["succeeded"]) << "</td><td>" << rate_cell(v["partially_succeeded"]) << "</td><td>"
            << rate_cell(v["failed"]) << "</td><td>" << mean_cell(v["goals_achieved"]) << "</td><td>"
            << mean_cell(v["replans"]) << "</td><td>" << cell(d["median_relative"]) << " / "
            << cell(d["p90_relative"]) << "</td><td>" << num(v["wall_s"]["total"], 1) << "</td></tr>";
    }
    out << "</table>";
    for (const char* plot : kPlotNames) out << "<figure>" << plot_svg(report, plot) << "</figure>";
    for (const json& v : report["variants"]) {
        out << "<h2>" << escape(v["name"]) << ": causes of failure</h2>";
        if (v["failure_causes"].empty())
            out << "<p>none: every mission succeeded</p>";
        else {
            out << "<table><tr><th>cause</th><th>missions</th></tr>";
            for (const json& c : v["failure_causes"])
                out << "<tr><td>" << escape(c["cause"]) << "</td><td>" << c["count"].get<int>()
                    << "</td></tr>";
            out << "</table>";
        }
    }
    out << "</body></html>\n";
    return out.str();
}

}  // namespace plansim::campaign
