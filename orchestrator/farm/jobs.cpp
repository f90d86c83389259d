#include "farm/jobs.hpp"

#include "core/errors.hpp"

namespace gouge::farm {

using nlohmann::json;

namespace {

json perturbed_json(const PerturbedJob& p, const std::string& kind) {
    return {{"kind", kind},
            {"run", p.run},
            {"pressure", p.pressure_mpa},
            {"start", p.start},
            {"amplitude", p.amplitude},
            {"twin", p.twin},
            {"t_prime", p.t_prime},
            {"index", p.index},
            {"out", p.out}};
}

PerturbedJob perturbed_from(const json& j) {
    return {j.at("run"),        j.at("pressure"), j.at("start"), j.at("amplitude"),
            j.value("twin", 0), j.at("t_prime"),  j.at("index"), j.at("out")};
}

struct ToJson {
    json operator()(const ConsolidateJob& c) const {
        return {
            {"kind", "consolidate"}, {"run", c.run}, {"pressure", c.pressure_mpa}, {"out", c.out}};
    }
    json operator()(const ReferenceJob& r) const {
        return {{"kind", "reference"},
                {"run", r.run},
                {"pressure", r.pressure_mpa},
                {"start", r.start},
                {"resume", r.resume},
                {"until", r.until},
                {"checkpoint_at", r.checkpoint_at},
                {"out", r.out},
                {"checkpoint_prefix", r.checkpoint_prefix},
                {"velocity", r.velocity},
                {"servo_gain", r.servo_gain}};
    }
    json operator()(const ForkPointJob& f) const {
        json cps = json::array();
        for (const auto& c : f.checkpoints) cps.push_back({{"path", c.path}, {"time", c.time}});
        return {{"kind", "fork"},       {"reference", f.reference},
                {"index", f.index},     {"pressure", f.pressure_mpa},
                {"start", f.start},     {"checkpoints", cps},
                {"t_prime", f.t_prime}, {"fork_time", f.fork_time},
                {"out", f.out}};
    }
    json operator()(const PerturbedJob& p) const { return perturbed_json(p, "perturbed"); }
    json operator()(const ClockAdvanceJob& c) const {
        json j = perturbed_json(c.perturbed, "clock_advance");
        if (c.until) j["until"] = *c.until;
        return j;
    }
};

ForkPointJob fork_point_from(const json& j) {
    ForkPointJob f{j.at("reference"), j.at("index"),     j.at("pressure"), j.at("start"), {},
                   j.at("t_prime"),   j.at("fork_time"), j.at("out")};
    for (const json& c : j.value("checkpoints", json::array()))
        f.checkpoints.push_back({c.at("path"), c.at("time")});
    return f;
}

}  // namespace

json to_json(const Job& job) {
    return std::visit(ToJson{}, job);
}

Job job_from_json(const json& j) {
    const std::string kind = j.value("kind", "");
    if (kind == "consolidate") return ConsolidateJob{j.at("run"), j.at("pressure"), j.at("out")};
    if (kind == "reference")
        return ReferenceJob{j.at("run"),
                            j.at("pressure"),
                            j.at("start"),
                            j.value("resume", ""),
                            j.at("until"),
                            j.value("checkpoint_at", std::vector<double>{}),
                            j.at("out"),
                            j.at("checkpoint_prefix"),
                            j.value("velocity", 0.0),
                            j.value("servo_gain", 0.0)};
    if (kind == "fork") return fork_point_from(j);
    if (kind == "perturbed") return perturbed_from(j);
    if (kind == "clock_advance") {
        ClockAdvanceJob c{perturbed_from(j), std::nullopt};
        if (j.contains("until")) c.until = j.at("until").get<double>();
        return c;
    }
    throw ConfigError("unknown job kind '" + kind + "'");
}

std::string job_key(const Job& job) {
    if (const auto* f = std::get_if<ForkPointJob>(&job))
        return "fork:" + f->reference.substr(0, 16) + ":" + std::to_string(f->index);
    return *job_run(job);
}

std::optional<std::string> job_run(const Job& job) {
    if (const auto* c = std::get_if<ConsolidateJob>(&job)) return c->run;
    if (const auto* r = std::get_if<ReferenceJob>(&job)) return r->run;
    if (const auto* p = std::get_if<PerturbedJob>(&job)) return p->run;
    if (const auto* c = std::get_if<ClockAdvanceJob>(&job)) return c->perturbed.run;
    return std::nullopt;
}

}  // namespace gouge::farm
