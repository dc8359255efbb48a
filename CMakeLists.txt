cmake_minimum_required(VERSION 3.25)
project(plansim VERSION 0.1.0 LANGUAGES CXX)

# planning/ must build and test with nothing of sim/, render/ or the HTTP
# stack; PLANSIM_PLANNING_ONLY proves it (and is quick to build).
option(PLANSIM_PLANNING_ONLY "Build planning/ and its tests alone" OFF)
option(PLANSIM_WERROR "Treat compiler warnings as errors (CI turns this on)" OFF)
option(PLANSIM_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(PLANSIM_TESTS "Build the test suite" ON)
option(PLANSIM_BENCH "Build the benchmarks (the bench target)" ON)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

add_compile_options(-Wall -Wextra)
if(PLANSIM_WERROR)
  add_compile_options(-Werror)
endif()
if(PLANSIM_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# Every module includes by path from the repository root: "planning/pddl/ast.hpp".
include_directories(${PROJECT_SOURCE_DIR})

find_package(Threads REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 REQUIRED)

add_subdirectory(planning)

if(PLANSIM_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_subdirectory(tests)
endif()
