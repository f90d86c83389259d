#include "io/material_reader.hpp"

namespace gouge {

using nlohmann::json;

namespace {

HookeCundallStrack read_material(JsonReader& r, const json& m, const std::string& path,
                                 std::string& law) {
    law = r.string(m, path, "law", std::nullopt, {"hooke_cundall_strack", "elastic_repulsion"});
    HookeCundallStrack h;
    if (law == "elastic_repulsion") {
        r.object(m, path, {"between", "law", "k"});
        h.kn = r.number(m, path, "k", std::nullopt, positive("M0/t0^2"));
    } else {
        r.object(m, path, {"between", "law", "kn", "ks", "mu_static", "mu_dynamic", "restitution"});
        h.kn = r.number(m, path, "kn", std::nullopt, positive("M0/t0^2"));
        h.ks = r.number(m, path, "ks", std::nullopt, non_negative("M0/t0^2"));
        h.mu_static = r.number(m, path, "mu_static", std::nullopt, non_negative());
        h.mu_dynamic = r.number(m, path, "mu_dynamic", std::nullopt, non_negative());
        if (h.mu_dynamic > h.mu_static)
            r.error(path + "/mu_dynamic", m.value("mu_dynamic", json()),
                    "must be <= mu_static (" + std::to_string(h.mu_static) + ")");
        h.restitution = r.number(m, path, "restitution", 1.0, in_range(0.01, 1.0));
    }
    return h;
}

}  // namespace

std::set<int> read_materials(JsonReader& r, const json& materials, const std::string& path,
                             ForceField& ff) {
    std::set<int> have;
    if (!materials.is_array()) {
        r.error(path, materials, "must be an array");
        return have;
    }
    for (size_t k = 0; k < materials.size(); ++k) {
        const std::string mp = path + "/" + std::to_string(k);
        const json& m = materials[k];
        if (!m.is_object()) {
            r.error(mp, m, "must be an object");
            continue;
        }
        const json between = m.value("between", json());
        std::optional<Kind> a, b;
        if (between.is_array() && between.size() == 2 && between[0].is_string() &&
            between[1].is_string()) {
            a = kind_from_name(between[0].get<std::string>());
            b = kind_from_name(between[1].get<std::string>());
        }
        if (!a || !b) {
            r.error(mp + "/between", between,
                    "must be two kinds from \"gouge\", \"hcp\", \"roughness\"");
            continue;
        }
        std::string law;
        const HookeCundallStrack h = read_material(r, m, mp, law);
        const int row = material_row(*a, *b);
        if (have.count(row))
            r.error(mp + "/between", between, "this pair of kinds already has a material");
        have.insert(row);
        have.insert(material_row(*b, *a));
        ff.set_material(*a, *b, h, law);
    }
    return have;
}

}  // namespace gouge
