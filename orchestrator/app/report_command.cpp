#include "app/report_command.hpp"

#include "app/campaign_folder.hpp"
#include "core/errors.hpp"

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <sys/wait.h>
#include <system_error>
#include <unistd.h>

namespace fs = std::filesystem;

namespace gouge {
namespace {

// The report scripts: $GOUGE_REPORTS, else ../share/gouge/reports next to this executable. That is
// the installed layout, and the build writes build/share/gouge/reports as a link to the source
// reports/, so one relative rule serves both and no source path is compiled in.
std::string reports_dir() {
    if (const char* env = std::getenv("GOUGE_REPORTS")) return env;
    std::error_code error;
    const fs::path exe = fs::read_symlink("/proc/self/exe", error);
    if (error)
        throw ConfigError("/proc/self/exe: cannot locate the campaign executable (" +
                          error.message() + "); set GOUGE_REPORTS to the report scripts' folder");
    return (exe.parent_path().parent_path() / "share" / "gouge" / "reports").string();
}

// Runs argv (no shell, so any folder name is safe) and waits; its exit code, 1 if it died.
int spawn(const std::vector<std::string>& argv) {
    std::vector<char*> args;
    for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    const pid_t pid = fork();
    if (pid < 0)
        throw std::runtime_error(std::string("cannot start the report: ") + strerror(errno));
    if (pid == 0) {
        execvp(args[0], args.data());
        _exit(127);
    }
    int status = 0;
    while (waitpid(pid, &status, 0) < 0)
        if (errno != EINTR) return 1;
    if (WIFEXITED(status) && WEXITSTATUS(status) == 127)
        throw ConfigError(argv[0] + ": cannot run it (is Python 3 installed? bash scripts/setup)");
    return WIFEXITED(status) ? WEXITSTATUS(status) : 1;
}

}  // namespace

int run_report(const ReportRequest& r) {
    for (const std::string& d : r.folders) db_of(d);
    for (const std::string& d : r.seeds) db_of(d);
    const bool fidelity = r.folders.size() > 1 || !r.seeds.empty();
    if (fidelity && r.seeds.size() < 2)
        throw ConfigError("--seeds: the fidelity chart of several folders needs at least two "
                          "folders of the full model's study with other seeds (got " +
                          std::to_string(r.seeds.size()) + ")");
    const std::string script =
        reports_dir() + (fidelity ? "/make_fidelity_report.py" : "/make_report.py");
    if (!fs::exists(script)) throw ConfigError(script + ": the report script is missing");
    const std::string python = fs::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
    std::vector<std::string> argv{python, script};
    argv.insert(argv.end(), r.folders.begin(), r.folders.end());
    if (fidelity) {
        argv.push_back("--seeds");
        argv.insert(argv.end(), r.seeds.begin(), r.seeds.end());
        argv.push_back("--campaign");
        argv.push_back(fs::read_symlink("/proc/self/exe").string());
    }
    // The report asks this very program for the tables it computes (python/gouge/binary.py).
    setenv("GOUGE_CAMPAIGN", fs::read_symlink("/proc/self/exe").c_str(), 0);
    if (!r.out.empty()) {
        argv.push_back("--out");
        argv.push_back(r.out);
    }
    return spawn(argv);
}

}  // namespace gouge
