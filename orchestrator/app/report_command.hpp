#pragma once
// `campaign report`: one folder draws the paper's figures (reports/make_report.py); several
// folders of one study, with --seeds, draw the fidelity chart (reports/make_fidelity_report.py):
// each cheaper model's error in the drop table against its cost.

#include <string>
#include <vector>

namespace gouge {

struct ReportRequest {
    std::vector<std::string> folders;  // the first is the full model when there are several
    std::vector<std::string> seeds;    // the full model's study with other seeds (fidelity only)
    std::string out;                   // empty: the script's default
};

// The script's exit code; ConfigError for a missing script, folder or too few seeds.
int run_report(const ReportRequest& request);

}  // namespace gouge
