// Issue 16, item 2: worlds are data. A ROS map uploaded over HTTP becomes a
// world a mission can name, is listed, survives a restart, cannot be
// deleted while a mission uses it, and bad uploads are 4xx naming the field
// with nothing left on disk. The map is drawn here: two rooms and a doorway.
#include <gtest/gtest.h>

#include <string>

#include "tests/http/server_process.hpp"

namespace plansim::http_test {
namespace {

using nlohmann::json;

std::string base64(const std::string& bytes) {
    static const char* alphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string out;
    unsigned buffer = 0;
    int bits = 0;
    for (unsigned char c : bytes) {
        buffer = (buffer << 8) | c;
        bits += 8;
        while (bits >= 6) out.push_back(alphabet[(buffer >> (bits -= 6)) & 63]);
    }
    if (bits > 0) out.push_back(alphabet[(buffer << (6 - bits)) & 63]);
    while (out.size() % 4) out.push_back('=');
    return out;
}

// 8 m × 5 m at 5 cm: an outer wall, a middle wall with a doorway below.
std::string two_rooms_pgm() {
    const int w = 160, h = 100;
    std::string px(std::size_t(w * h), char(254));
    auto fill = [&](int x0, int y0, int x1, int y1) {
        for (int y = y0; y < y1; ++y)
            for (int x = x0; x < x1; ++x) px[std::size_t(y * w + x)] = 0;
    };
    fill(0, 0, w, 4), fill(0, h - 4, w, h), fill(0, 0, 4, h), fill(w - 4, 0, w, h), fill(78, 0, 82, 60);
    return "P5\n160 100\n255\n" + px;
}

const std::string kYaml = "image: lab.pgm\nresolution: 0.05\norigin: [-1.0, -2.0, 0.0]\nnegate: 0\n";
const std::string kWaypoints =
    "waypoint_frameid: map\nwp0: [0.5, 0.5, 0.0]\nwp1: [1.5, 1.5, 0.0]\nwp2: [5.0, 0.5, 1.57]\n";

json upload(const std::string& name) {
    return {{"name", name},
            {"map_yaml", kYaml},
            {"image_base64", base64(two_rooms_pgm())},
            {"waypoints_yaml", kWaypoints}};
}

std::string field_of(const Response& r) {
    const json j = json::parse(r.body, nullptr, false);
    return j.is_object() ? j["error"].value("field", "") : "";
}

TEST(HttpWorlds, AnUploadedMapIsAWorldMissionsRunInUntilItIsDeleted) {
    ServerProcess s("worlds_upload");
    const Response created = s.post("/worlds", upload("lab"));
    expect_conforms("POST", "/worlds", created);
    ASSERT_EQ(created.status, 201) << created.body;
    EXPECT_EQ(created.header("location"), "/worlds/lab");
    EXPECT_EQ(created.json()["waypoints"], 3);
    const Response listed = s.get("/worlds");
    expect_conforms("GET", "/worlds", listed);
    bool found = false;
    const json worlds = listed.json()["worlds"];
    for (const json& w : worlds) found = found || (w["name"] == "lab" && w["uploaded"].get<bool>());
    EXPECT_TRUE(found) << listed.body;
    EXPECT_EQ(s.get("/worlds/lab/map.png").status, 200);

    // It survives a restart, and a mission runs in it.
    s.stop(SIGTERM);
    s.start();
    EXPECT_EQ(s.get("/worlds/lab").status, 200);
    const Response mission = s.post("/missions", {{"world", "lab"}, {"render", {{"video", false}}}});
    ASSERT_EQ(mission.status, 202) << mission.body;
    const std::string id = mission.json()["id"];
    const Response busy = s.send("DELETE", "/worlds/lab", json::object());
    expect_conforms("DELETE", "/worlds/lab", busy);
    EXPECT_EQ(busy.status, 409) << busy.body;
    s.get("/missions/" + id + "/events", {"-N", "--max-time", "300", "-H", "Accept: text/event-stream"});
    EXPECT_EQ(s.get("/missions/" + id).json()["status"], "succeeded");

    const Response deleted = s.send("DELETE", "/worlds/lab", json::object());
    expect_conforms("DELETE", "/worlds/lab", deleted);
    EXPECT_EQ(deleted.status, 200) << deleted.body;
    EXPECT_EQ(s.get("/worlds/lab").status, 404);
    EXPECT_FALSE(fs::exists(s.dir() / "data/worlds/lab"));
    EXPECT_EQ(s.get("/missions/" + id).json()["world"], "lab");  // the record stays
    // The name is free again.
    EXPECT_EQ(s.post("/worlds", upload("lab")).status, 201);
}

TEST(HttpWorlds, BadUploadsAre4xxNamingTheFieldAndLeaveNothing) {
    ServerProcess s("worlds_bad");
    auto with = [](const std::string& key, const json& value) {
        json body = upload("bad");
        body[key] = value;
        return body;
    };
    const std::pair<json, std::pair<int, std::string>> cases[] = {
        {with("image_base64", base64("P7 not an image")), {422, "image_base64"}},
        {with("image_base64", "!!"), {400, "image_base64"}},
        {with("map_yaml", "image: lab.pgm\nresolution: 0\norigin: [0, 0, 0]\n"), {422, "map_yaml"}},
        {with("map_yaml", "image: ../../etc/lab.pgm\nresolution: 0.05\norigin: [0, 0, 0]\n"),
         {422, "map_yaml"}},
        {with("waypoints_yaml", "wp0: [0.5, 0.5, 0.0]\nwp9: [40.0, 1.0, 0.0]\n"), {422, "waypoints_yaml"}},
        {with("name", "9lives"), {400, "name"}},
        {with("colour", "red"), {400, "colour"}},
    };
    for (const auto& [body, want] : cases) {
        const Response r = s.post("/worlds", body);
        expect_conforms("POST", "/worlds", r);
        EXPECT_EQ(r.status, want.first) << body.dump().substr(0, 200) << ": " << r.body;
        EXPECT_EQ(field_of(r), want.second) << r.body;
    }
    EXPECT_EQ(s.post("/worlds", upload("campus")).status, 409);  // a built-in name
    const Response builtin = s.send("DELETE", "/worlds/campus", json::object());
    EXPECT_EQ(builtin.status, 409) << builtin.body;
    EXPECT_EQ(s.send("DELETE", "/worlds/nowhere", json::object()).status, 404);
    if (fs::exists(s.dir() / "data/worlds")) {
        EXPECT_TRUE(fs::is_empty(s.dir() / "data/worlds"));  // no half-written world, no upload left
    }
    EXPECT_EQ(s.get("/health").status, 200);
}

}  // namespace
}  // namespace plansim::http_test
