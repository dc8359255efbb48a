# plansim-make-campus regenerates assets/worlds/campus/ (campus.glb, world.json):
#   cmake --build BUILD --target plansim-make-campus && BUILD/assets/generator/plansim-make-campus --out assets/worlds/campus
add_executable(plansim-make-campus make_campus.cpp)
target_link_libraries(plansim-make-campus PRIVATE plansim::assimp nlohmann_json::nlohmann_json CLI11::CLI11)
