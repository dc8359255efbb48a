// plansim-world import MAP.yaml [--waypoints W.yaml] [--rooms R.json] [--prm N] -o DIR:
// a world folder from a ROS map_server map (see world_import.hpp). Exit 0 with
// a summary on stdout; 2 with the reason on stderr when the input is bad.
#include <iostream>

#include <CLI/CLI.hpp>

#include "assets/importer/world_import.hpp"

int main(int argc, char** argv) {
    using namespace plansim::assets;
    CLI::App app{"plansim-world: worlds from ROS maps"};
    app.require_subcommand(1);
    CLI::App* import =
        app.add_subcommand("import", "a world folder from map_server's MAP.yaml and its image");
    ImportOptions o;
    std::string out, waypoints, rooms, map;
    int prm = 0;
    PrmOptions prm_options;
    import->add_option("map", map, "map_server's YAML (image, resolution, origin, ...)")->required();
    import->add_option("-o,--out", out, "the world folder to write (replaced whole)")->required();
    import->add_option("--waypoints", waypoints,
                       "ROSPlan's waypoints.yaml (or its wp0[x,y,theta] text form)");
    import->add_option("--rooms", rooms, "rooms as JSON: [{name, label, waypoint, min, max}]");
    import->add_option("--prm", prm,
                       "generate N waypoints as ROSPlan's create_prm does (without --waypoints)");
    import->add_option("--min-distance", prm_options.min_distance, "create_prm: metres between waypoints")
        ->capture_default_str();
    import
        ->add_option("--casting-distance", prm_options.casting_distance,
                     "create_prm: a new waypoint lies within this of one placed")
        ->capture_default_str();
    import
        ->add_option("--connecting-distance", prm_options.connecting_distance,
                     "create_prm: waypoints this close with a free line are connected")
        ->capture_default_str();
    import->add_option("--seed", prm_options.seed, "create_prm's random seed")->capture_default_str();
    import->add_option("--name", o.name, "the world's name (default: the folder's)");
    import->add_option("--wall-height", o.wall_height, "metres")->capture_default_str();
    CLI11_PARSE(app, argc, argv);

    o.map_yaml = map;
    if (!waypoints.empty()) o.waypoints = waypoints;
    if (!rooms.empty()) o.rooms = rooms;
    if (prm > 0) {
        prm_options.nr_waypoints = prm;
        o.prm = prm_options;
    }
    try {
        const ImportSummary s = import_world(o, out);
        std::cout << "wrote " << out << ": " << s.width << " x " << s.height << " cells, " << s.wall_boxes
                  << " wall boxes, " << s.unknown_boxes << " unknown, " << s.floor_tiles << " floor tiles, "
                  << s.waypoints << " waypoints, " << s.connections << " connections\n";
    } catch (const MapError& e) {
        std::cerr << "plansim-world: " << e.what() << "\n";
        return 2;
    } catch (const std::exception& e) {
        std::cerr << "plansim-world: " << e.what() << "\n";
        return 1;
    }
    return 0;
}
