#include "server/world_catalog.hpp"

#include <fstream>
#include <stdexcept>

namespace plansim::server {

WorldCatalog::WorldCatalog(const std::vector<std::filesystem::path>& roots, std::filesystem::path uploads)
    : uploads_(std::move(uploads)) {
    for (const auto& root : roots) add_root(root);
    if (!uploads_.empty()) add_root(uploads_);
}

std::shared_ptr<const WorldEntry> WorldCatalog::read(const std::filesystem::path& folder) {
    const std::filesystem::path file = folder / "world.json";
    std::ifstream in(file);
    nlohmann::json doc = nlohmann::json::parse(in, nullptr, false);
    if (doc.is_discarded() || !doc.is_object())
        throw std::runtime_error(file.string() + ": not a JSON object");
    if (!doc.contains("name") || !doc["name"].is_string())
        throw std::runtime_error(file.string() + ": name: missing or not a string");
    std::string name = doc["name"];
    return std::make_shared<const WorldEntry>(WorldEntry{name, folder, std::move(doc)});
}

void WorldCatalog::add_root(const std::filesystem::path& root) {
    std::error_code ec;
    if (!std::filesystem::is_directory(root, ec)) return;
    for (const auto& dir : std::filesystem::directory_iterator(root)) {
        if (!dir.is_directory() || !std::filesystem::is_regular_file(dir.path() / "world.json")) continue;
        auto entry = read(dir.path());
        worlds_[entry->name] = std::move(entry);
    }
}

std::shared_ptr<const WorldEntry> WorldCatalog::find(const std::string& name) const {
    std::lock_guard lock(mutex_);
    auto it = worlds_.find(name);
    return it == worlds_.end() ? nullptr : it->second;
}

std::vector<std::shared_ptr<const WorldEntry>> WorldCatalog::all() const {
    std::lock_guard lock(mutex_);
    std::vector<std::shared_ptr<const WorldEntry>> out;
    for (const auto& [name, w] : worlds_) out.push_back(w);
    return out;
}

bool WorldCatalog::uploaded(const std::string& name) const {
    const auto w = find(name);
    return w && !uploads_.empty() && w->folder.parent_path() == uploads_;
}

std::shared_ptr<const WorldEntry> WorldCatalog::add_uploaded(const std::string& name) {
    auto entry = read(uploads_ / name);
    std::lock_guard lock(mutex_);
    worlds_[entry->name] = entry;
    return entry;
}

void WorldCatalog::remove(const std::string& name) {
    std::lock_guard lock(mutex_);
    worlds_.erase(name);
}

nlohmann::json WorldCatalog::summary(const WorldEntry& world) {
    const auto& d = world.document;
    return {{"name", world.name},
            {"description", d.value("description", "")},
            {"url", "/worlds/" + world.name},
            {"waypoints", d.contains("waypoints") ? d["waypoints"].size() : 0},
            {"rooms", d.contains("rooms") ? d["rooms"].size() : 0}};
}

nlohmann::json WorldCatalog::details(const WorldEntry& world) {
    const auto& d = world.document;
    nlohmann::json out = {{"name", world.name}, {"description", d.value("description", "")}};
    for (const char* key : {"bounds", "robot"})
        if (d.contains(key)) out[key] = d[key];
    for (const char* key : {"waypoints", "rooms", "doors", "corridors", "cameras"})
        out[key] = d.value(key, nlohmann::json::array());
    out["map_url"] = "/worlds/" + world.name + "/map.png";
    return out;
}

}  // namespace plansim::server
