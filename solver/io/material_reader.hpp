#pragma once
// Contact materials from JSON: a list of {"between": [kind, kind], "law": ..., parameters}.
//   hooke_cundall_strack: kn, ks, mu_static, mu_dynamic
//   elastic_repulsion:    k (the frictionless member of the same family)

#include "contact/force_field.hpp"
#include "io/json_reader.hpp"

#include <nlohmann/json.hpp>

#include <set>
#include <string>

namespace gouge {

// Sets the listed materials on `ff`; returns the material rows given (both orders of each pair).
std::set<int> read_materials(JsonReader& r, const nlohmann::json& materials,
                             const std::string& path, ForceField& ff);

}  // namespace gouge
