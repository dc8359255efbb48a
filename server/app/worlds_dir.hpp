// Where the executables look for worlds when no flag says: shared by
// plansim-server, plansim-run and plansim-campaign.
#pragma once

#include <filesystem>

namespace plansim::server {

// assets/worlds under the working directory when there is one, else the source tree's.
std::filesystem::path default_worlds_dir();

}  // namespace plansim::server
