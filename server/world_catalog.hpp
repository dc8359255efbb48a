// The worlds a mission may name: every assets/worlds/<name>/world.json, read
// once at start. sim/ owns the full loader (meshes, physics); this catalog
// only reads what the API shows about a world (waypoints, rooms, doors,
// corridors, cameras) and where its folder is, so a client's world name is
// looked up here and never joined into a path.
#pragma once

#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace plansim::server {

struct WorldEntry {
    std::string name;
    std::filesystem::path folder;  // the world.json's folder
    nlohmann::json document;       // world.json as read
};

class WorldCatalog {
public:
    // Reads <root>/*/world.json for each root; a later root's world replaces
    // an earlier one of the same name. Throws std::runtime_error naming the
    // file when a world.json is not JSON or lacks its name; an absent root
    // adds nothing.
    explicit WorldCatalog(const std::vector<std::filesystem::path>& roots);

    const WorldEntry* find(const std::string& name) const;
    std::vector<const WorldEntry*> all() const;

    // What GET /worlds lists and GET /worlds/{world} shows.
    static nlohmann::json summary(const WorldEntry& world);
    static nlohmann::json details(const WorldEntry& world);

private:
    void add_root(const std::filesystem::path& root);

    std::map<std::string, WorldEntry> worlds_;
};

}  // namespace plansim::server
