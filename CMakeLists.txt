cmake_minimum_required(VERSION 3.25)
project(plansim VERSION 0.1.0 LANGUAGES CXX)

# planning/ must build and test with nothing of sim/, render/ or the HTTP
# stack; PLANSIM_PLANNING_ONLY proves it (and is quick to build).
option(PLANSIM_PLANNING_ONLY "Build planning/ and its tests alone" OFF)
option(PLANSIM_WERROR "Treat compiler warnings as errors (CI turns this on)" OFF)
option(PLANSIM_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(PLANSIM_TESTS "Build the test suite" ON)
option(PLANSIM_BENCH "Build the benchmarks (the bench target)" ON)
# libFuzzer targets (tests/fuzz/), instrumented with ASan+UBSan; clang only.
# scripts/fuzz.sh configures a build with it.
option(PLANSIM_FUZZ "Build the fuzz targets (clang)" OFF)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

add_compile_options(-Wall -Wextra)
# GCC 12's -Wrestrict fires inside libstdc++ on plain std::string concatenation
# ("\n" + std::string(n, ' ')) at -O2 and above: a false positive (GCC bug
# 105329, fixed in 13) that -Werror would turn into a broken build.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  add_compile_options(-Wno-restrict)
endif()
if(PLANSIM_WERROR)
  add_compile_options(-Werror)
endif()
if(PLANSIM_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "PLANSIM_FUZZ needs clang: -DCMAKE_CXX_COMPILER=clang++")
  endif()
  # Coverage for the fuzzer in every library; the targets add -fsanitize=fuzzer.
  add_compile_options(-fsanitize=fuzzer-no-link)
  set(PLANSIM_SANITIZE ON)
endif()
if(PLANSIM_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
  # The sanitizers' instrumentation makes GCC's -Wmaybe-uninitialized see
  # uninitialised reads inside libstdc++ (std::regex, std::function) that the
  # normal build does not; keep it a warning there (clang has no such warning).
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    add_compile_options(-Wno-error=maybe-uninitialized)
  endif()
endif()

# Every module includes by path from the repository root: "planning/pddl/ast.hpp".
include_directories(${PROJECT_SOURCE_DIR})

find_package(Threads REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 REQUIRED)

add_subdirectory(planning)

# web_api/: Debian's cpp-httplib is a compiled library built with OpenSSL,
# zlib and brotli support; its pkg-config -D flags must reach every file that
# includes httplib.h (without them a program links, then crashes). The
# imported target carries them as compile options. It and spdlog are found in
# every build, the planning-only one too: the connection park's test and the
# HTTP request fuzz target are built there.
find_package(PkgConfig REQUIRED)
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET GLOBAL cpp-httplib)
add_library(plansim::httplib ALIAS PkgConfig::HTTPLIB)
find_package(spdlog REQUIRED)

# The other modules' libraries. sim/, render/, server/ and web_api/ have no code
# yet, but every package they will build with is looked up now, so a machine
# that lacks one fails here, at configure time, and not in a later issue.
# Each becomes a plansim::<name> target for those modules to link.
if(NOT PLANSIM_PLANNING_ONLY)

  # sim/: ODE (Debian's is double precision: never define dSINGLE), OMPL, assimp.
  pkg_check_modules(ODE REQUIRED IMPORTED_TARGET ode)
  add_library(plansim::ode ALIAS PkgConfig::ODE)
  # OMPL's pkg-config file adds -std=c++14 and a broken -L; its CMake file is
  # right, and lists the Boost libraries it links with. Find those first so a
  # missing libboost-*-dev is named as such.
  find_package(Boost 1.74 REQUIRED COMPONENTS serialization filesystem system)
  find_package(ompl REQUIRED)
  add_library(plansim_ompl INTERFACE)
  target_include_directories(plansim_ompl SYSTEM INTERFACE ${OMPL_INCLUDE_DIRS})
  target_link_libraries(plansim_ompl INTERFACE ${OMPL_LIBRARIES})
  add_library(plansim::ompl ALIAS plansim_ompl)
  find_package(assimp 5 REQUIRED CONFIG)
  add_library(plansim::assimp ALIAS assimp::assimp)

  # render/: OSMesa alone (never libGL beside it), OpenCV for images and video.
  pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
  add_library(plansim::osmesa ALIAS PkgConfig::OSMESA)
  find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs videoio)
  add_library(plansim_opencv INTERFACE)
  target_link_libraries(plansim_opencv INTERFACE ${OpenCV_LIBS})
  add_library(plansim::opencv ALIAS plansim_opencv)

  find_package(SQLite3 REQUIRED)
  add_library(plansim::sqlite3 ALIAS SQLite::SQLite3)
  pkg_check_modules(ESPEAK REQUIRED IMPORTED_TARGET espeak-ng)
  add_library(plansim::espeak ALIAS PkgConfig::ESPEAK)
  # pocketsphinx.pc names /usr/include/sphinxbase, which Debian does not ship;
  # an imported target would refuse the missing directory, so keep those that exist.
  pkg_check_modules(SPHINX REQUIRED pocketsphinx sphinxbase)
  set(sphinx_includes "")
  foreach(dir ${SPHINX_INCLUDE_DIRS})
    if(EXISTS "${dir}")
      list(APPEND sphinx_includes "${dir}")
    endif()
  endforeach()
  add_library(plansim_sphinx INTERFACE)
  target_include_directories(plansim_sphinx SYSTEM INTERFACE ${sphinx_includes})
  target_link_directories(plansim_sphinx INTERFACE ${SPHINX_LIBRARY_DIRS})
  target_link_libraries(plansim_sphinx INTERFACE ${SPHINX_LIBRARIES})
  target_compile_options(plansim_sphinx INTERFACE ${SPHINX_CFLAGS_OTHER})
  add_library(plansim::sphinx ALIAS plansim_sphinx)

  add_subdirectory(assets/generator)
  add_subdirectory(sim)
  add_subdirectory(sim/speech)
  add_subdirectory(render)
  # assets/importer/: ROS map_server YAML is read with yaml-cpp.
  find_package(yaml-cpp REQUIRED)
  add_subdirectory(assets/importer)
  add_subdirectory(server)
  add_subdirectory(web)
  add_subdirectory(web_api)
endif()

if(PLANSIM_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_subdirectory(tests)
endif()
if(PLANSIM_TESTS OR PLANSIM_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

# The planner bench needs planning/ alone; tests/bench/CMakeLists.txt says how to run it.
if(PLANSIM_BENCH)
  add_subdirectory(tests/bench)
endif()
