#include "io/inspect.hpp"

#include "io/run_file.hpp"
#include "neighbor/pair_list.hpp"

#include <iomanip>
#include <map>

namespace gouge {

void describe_file(const std::string& path, std::ostream& out) {
    const RestoredRun run = read_run_file(path);  // verifies every checksum
    const Simulation& s = run.sim;
    std::map<std::string, int> by_group;
    for (const Group& g : s.p.group) ++by_group[group_name(g)];
    Index touching = 0;
    for (Index i = 0; i < s.p.size(); ++i) {
        for (Index k = s.pairs.owner_begin(i); k < s.pairs.owner_end(i); ++k) {
            const Index j = s.pairs.partner[k];
            Vec3 d = s.p.x.col(j) - s.p.x.col(i);
            d[0] += s.pairs.shift_x[k];
            if (d.norm() < s.p.radius[i] + s.p.radius[j]) ++touching;
        }
    }
    out << path << ": gouge run file, format version " << run.format_version
        << " (checksums verified)\n";
    out << "  time " << std::setprecision(10) << s.time() << " t0, step " << s.step << ", dt "
        << s.dt << ", integrator " << integrator_name(s.integrator) << "\n";
    out << "  particles " << s.p.size() << ":";
    for (const auto& [name, count] : by_group) out << " " << name << "=" << count;
    out << "\n  bonds " << s.bonds.size() << ", pairs in list " << s.pairs.pair_count()
        << ", touching " << touching << "\n";
    out << "  boundary sets:";
    for (const auto& b : s.sets) out << " " << b.name << "(" << b.members.size() << ")";
    out << "\n  series: " << s.series.rows() << " samples";
    if (s.series.rows()) {
        const auto& t = s.series.column("time");
        out << " from t=" << t.front() << " to t=" << t.back();
    }
    out << "\n  provenance: gouge " << run.provenance.gouge_version << ", git "
        << run.provenance.git_hash << ", scene " << run.provenance.scene_hash;
    if (!run.provenance.run_id.empty()) out << ", run " << run.provenance.run_id;
    out << "\n";
}

}  // namespace gouge
