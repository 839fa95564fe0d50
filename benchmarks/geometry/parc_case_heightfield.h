// The terrain of a PARC case (../shared/parc/cases/<name>/input.json, terrain_data) for the
// geometry benchmarks; nullopt when the shared data is not beside the checkout.
#pragma once

#include <fstream>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "geometry/heightfield.h"

namespace motionopt {

inline std::string parc_case_dir(const std::string& name) {
  return std::string(MOTIONOPT_SHARED_DIR) + "/parc/cases/" + name + "/";
}

inline std::optional<Heightfield> load_parc_case_heightfield(const std::string& name) {
  std::ifstream input(parc_case_dir(name) + "input.json");
  if (!input) return std::nullopt;
  const nlohmann::json terrain = nlohmann::json::parse(input)["terrain_data"];
  Heightfield hf;
  hf.nx = static_cast<int>(terrain["hf"].size());
  hf.ny = static_cast<int>(terrain["hf"][0].size());
  hf.dx = terrain["dx"];
  hf.min_point = Eigen::Vector2d(terrain["min_point"][0], terrain["min_point"][1]);
  for (const auto& row : terrain["hf"]) {
    for (double h : row) hf.heights.push_back(h);
  }
  return hf;
}

}  // namespace motionopt
