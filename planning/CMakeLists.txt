# planning/: the PDDL language, knowledge base, plan format, validator (and the
# planner). Depends on the C++ standard library alone; the command-line tool
# adds CLI11 and nlohmann-json.
file(GLOB PLANNING_SOURCES CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/*/*.cpp)
list(FILTER PLANNING_SOURCES EXCLUDE REGEX "/cli/")

add_library(plansim_planning STATIC ${PLANNING_SOURCES})
target_compile_features(plansim_planning PUBLIC cxx_std_20)
target_link_libraries(plansim_planning PUBLIC Threads::Threads)

add_executable(plansim ${CMAKE_CURRENT_SOURCE_DIR}/cli/plansim.cpp)
target_link_libraries(plansim PRIVATE plansim_planning CLI11::CLI11)
