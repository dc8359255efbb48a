# sim/: the simulated world (plansim_sim). speech/ is its own library, cli/ the
# plansim-sim tool.
file(GLOB SIM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/*/*.cpp)
list(FILTER SIM_SOURCES EXCLUDE REGEX "/(cli|speech)/")

add_library(plansim_sim STATIC ${SIM_SOURCES})
target_compile_features(plansim_sim PUBLIC cxx_std_20)
target_link_libraries(plansim_sim
  PUBLIC plansim::ode plansim::ompl nlohmann_json::nlohmann_json
  PRIVATE plansim::assimp plansim::opencv Threads::Threads)

add_executable(plansim-sim ${CMAKE_CURRENT_SOURCE_DIR}/cli/plansim_sim.cpp)
target_link_libraries(plansim-sim PRIVATE plansim_sim CLI11::CLI11)
