# plansim-make-campus regenerates assets/worlds/campus/ (campus.glb, world.json):
#   cmake --build BUILD --target plansim-make-campus && BUILD/assets/generator/plansim-make-campus --out assets/worlds/campus
# plansim_scene_export writes a world's meshes as glTF; the map importer uses it too.
add_library(plansim_scene_export STATIC scene_export.cpp)
target_include_directories(plansim_scene_export PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(plansim_scene_export PUBLIC plansim::assimp)

add_executable(plansim-make-campus make_campus.cpp)
target_link_libraries(plansim-make-campus PRIVATE plansim_scene_export nlohmann_json::nlohmann_json CLI11::CLI11)
