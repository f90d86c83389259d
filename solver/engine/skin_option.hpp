#pragma once
// The `--skin` option of `dem run` and `campaign run/resume`: the pair list's skin in L0, a
// speed setting (Simulation::set_skin). CLI::Range lets NaN through, so the check is ours.

#include <CLI/CLI.hpp>

#include <cmath>
#include <string>

namespace gouge {

inline CLI::Option* add_skin_option(CLI::App* app, double& skin, const std::string& what) {
    return app
        ->add_option("--skin", skin,
                     "pair-list skin (L0) " + what +
                         ": a speed setting, the results are the same bits at any skin")
        ->check(CLI::Validator(
            [](std::string& text) -> std::string {
                char* end = nullptr;
                const double s = std::strtod(text.c_str(), &end);
                if (end == text.c_str() || *end != '\0' || !std::isfinite(s) || s < 1e-6 ||
                    s > 10.0)
                    return "expected a skin in [1e-6, 10] L0, got '" + text + "'";
                return "";
            },
            "SKIN in [1e-6, 10]"));
}

}  // namespace gouge
