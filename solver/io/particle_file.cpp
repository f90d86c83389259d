#include "io/particle_file.hpp"

#include "core/errors.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iomanip>
#include <limits>
#include <sstream>
#include <unordered_set>
#include <vector>

namespace gouge {

void read_particle_file(const std::string& path, Particles& p) {
    std::ifstream in(path);
    if (!in) throw ConfigError(path + ": cannot open the particle file");
    struct Row {
        Id id;
        double c[11];
        int ncols;
        Group g;
    };
    std::vector<Row> rows;
    std::unordered_set<Id> seen;
    std::string line;
    int lineno = 0;
    while (std::getline(in, line)) {
        ++lineno;
        const auto first = line.find_first_not_of(" \t\r");
        if (first == std::string::npos || line[first] == '#') continue;
        std::istringstream ss(line);
        std::vector<std::string> tok;
        for (std::string t; ss >> t;) tok.push_back(t);
        const std::string where = path + ":" + std::to_string(lineno) + ": ";
        if (tok.size() != 6 && tok.size() != 12)
            throw ConfigError(where +
                              "expected 6 columns (id x y z radius group) or 12 (... vx vy "
                              "vz wx wy wz), found " +
                              std::to_string(tok.size()));
        Row r{};
        try {
            size_t used = 0;
            r.id = std::stoll(tok[0], &used);
            if (used != tok[0].size()) throw std::invalid_argument("id");
        } catch (const std::exception&) {
            throw ConfigError(where + "id '" + tok[0] + "' must be an integer");
        }
        if (!seen.insert(r.id).second) throw ConfigError(where + "id " + tok[0] + " appears twice");
        const char* names[] = {"x", "y", "z", "radius", "", "vx", "vy", "vz", "wx", "wy", "wz"};
        r.ncols = static_cast<int>(tok.size());
        for (int c = 1; c < r.ncols; ++c) {
            if (c == 5) continue;
            try {
                size_t used = 0;
                r.c[c - 1] = std::stod(tok[c], &used);
                if (used != tok[c].size() || !std::isfinite(r.c[c - 1]))
                    throw std::invalid_argument("x");
            } catch (const std::exception&) {
                throw ConfigError(where + names[c - 1] + " = '" + tok[c] +
                                  "' must be a finite number");
            }
        }
        if (!(r.c[3] > 0)) throw ConfigError(where + "radius = " + tok[4] + " must be > 0 (L0)");
        std::optional<Group> g = group_from_name(tok[5]);
        if (!g) {
            try {
                size_t used = 0;
                const int code = std::stoi(tok[5], &used);
                if (used == tok[5].size()) g = group_from_code(code);
            } catch (const std::exception&) {
            }
        }
        if (!g)
            throw ConfigError(where + "group '" + tok[5] +
                              "' must be gouge, substrate_hcp, substrate_roughness, driver_hcp, "
                              "driver_roughness or a code 0..4");
        r.g = *g;
        rows.push_back(r);
    }
    if (rows.empty()) throw ConfigError(path + ": no particles in the file");
    p.resize(static_cast<Index>(rows.size()));
    for (Index i = 0; i < p.size(); ++i) {
        const Row& r = rows[i];
        p.id[i] = r.id;
        p.x.col(i) = Vec3(r.c[0], r.c[1], r.c[2]);
        p.radius[i] = r.c[3];
        p.group[i] = r.g;
        if (r.ncols == 12) {
            p.v.col(i) = Vec3(r.c[5], r.c[6], r.c[7]);
            p.w.col(i) = Vec3(r.c[8], r.c[9], r.c[10]);
        }
    }
}

void write_particle_file(const std::string& path, const Particles& p) {
    const std::string tmp = path + ".tmp";
    {
        errno = 0;
        std::ofstream out(tmp);
        if (!out) throw IoError(path + ": cannot write the particle file" + os_cause());
        out << "# id x y z radius group vx vy vz wx wy wz\n";
        out << std::setprecision(17);
        for (Index i = 0; i < p.size(); ++i) {
            out << p.id[i] << ' ' << p.x(0, i) << ' ' << p.x(1, i) << ' ' << p.x(2, i) << ' '
                << p.radius[i] << ' ' << group_name(p.group[i]);
            for (int a = 0; a < 3; ++a) out << ' ' << p.v(a, i);
            for (int a = 0; a < 3; ++a) out << ' ' << p.w(a, i);
            out << '\n';
        }
        out.close();  // the last buffered bytes are written here, and may fail here
        if (!out) {
            std::remove(tmp.c_str());
            throw IoError(path + ": write failed" + os_cause());
        }
    }
    if (std::rename(tmp.c_str(), path.c_str()) != 0)
        throw IoError(path + ": cannot rename the temporary file into place" + os_cause());
}

}  // namespace gouge
