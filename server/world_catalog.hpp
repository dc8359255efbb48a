// The worlds a mission may name: every assets/worlds/<name>/world.json, read
// once at start. sim/ owns the full loader (meshes, physics); this catalog
// only reads what the API shows about a world (waypoints, rooms, doors,
// corridors, cameras) and where its folder is, so a client's world name is
// looked up here and never joined into a path.
#pragma once

#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace plansim::server {

struct WorldEntry {
    std::string name;
    std::filesystem::path folder;  // the world.json's folder
    nlohmann::json document;       // world.json as read
};

// Thread-safe: worlds uploaded over HTTP join and leave it while missions
// run; a mission holds its entry, so a world's record outlives its removal.
class WorldCatalog {
public:
    // Reads <root>/*/world.json for each root; a later root's world replaces
    // an earlier one of the same name. Throws std::runtime_error naming the
    // file when a world.json is not JSON or lacks its name; an absent root
    // adds nothing. `uploads`: the folder of uploaded worlds (read last;
    // empty: none may be uploaded).
    explicit WorldCatalog(const std::vector<std::filesystem::path>& roots,
                          std::filesystem::path uploads = {});

    std::shared_ptr<const WorldEntry> find(const std::string& name) const;
    std::vector<std::shared_ptr<const WorldEntry>> all() const;

    // Uploaded worlds: <uploads>/<name>/ holds them.
    const std::filesystem::path& uploads() const { return uploads_; }
    bool uploaded(const std::string& name) const;
    // Reads <uploads>/<name>/world.json into the catalog (throws as the constructor does).
    std::shared_ptr<const WorldEntry> add_uploaded(const std::string& name);
    void remove(const std::string& name);

    // What GET /worlds lists and GET /worlds/{world} shows.
    static nlohmann::json summary(const WorldEntry& world);
    static nlohmann::json details(const WorldEntry& world);

private:
    void add_root(const std::filesystem::path& root);
    static std::shared_ptr<const WorldEntry> read(const std::filesystem::path& folder);

    std::filesystem::path uploads_;
    mutable std::mutex mutex_;
    std::map<std::string, std::shared_ptr<const WorldEntry>> worlds_;
};

}  // namespace plansim::server
