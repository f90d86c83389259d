#include "farm/mpi_farm.hpp"

#include "core/errors.hpp"
#include "core/stop.hpp"
#include "domain/mpi_session.hpp"
#include "domain/ordered_gather.hpp"
#include "domain/slab_partition.hpp"
#include "farm/executor.hpp"

#include <mpi.h>

#include <chrono>
#include <map>
#include <thread>

namespace gouge::farm {

namespace {

constexpr int tag_job = 1, tag_event = 2, tag_stop = 3, tag_interrupt = 4;

void send(const std::string& text, int to, int tag, MPI_Comm comm = MPI_COMM_WORLD) {
    MPI_Send(text.data(), static_cast<int>(text.size()), MPI_CHAR, to, tag, comm);
}

std::string receive(int from, int tag, MPI_Status* status, MPI_Comm comm = MPI_COMM_WORLD) {
    MPI_Status probe;
    MPI_Probe(from, tag, comm, &probe);
    int size = 0;
    MPI_Get_count(&probe, MPI_CHAR, &size);
    std::string text(static_cast<size_t>(size), '\0');
    MPI_Recv(text.data(), size, MPI_CHAR, probe.MPI_SOURCE, probe.MPI_TAG, comm, status);
    return text;
}

// The next message from `from` on `comm`, polled every 20 ms: an idle rank leaves its core to
// the ranks that compute (a blocking receive of Open MPI spins).
std::string wait_for_message(int from, MPI_Comm comm, int* tag) {
    while (true) {
        int flag = 0;
        MPI_Status st;
        MPI_Iprobe(from, MPI_ANY_TAG, comm, &flag, &st);
        if (flag) {
            *tag = st.MPI_TAG;
            return receive(from, st.MPI_TAG, &st, comm);
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
}

class MpiFarm final : public Farm {
public:
    MpiFarm(const WorkerGroups& groups, int threads) : groups_(groups), threads_(threads) {
        for (size_t g = 0; g < groups.leaders.size(); ++g)
            idle_[groups.leaders[g]] = groups.sizes[g];
    }
    int slots() const override { return static_cast<int>(groups_.leaders.size()); }
    int busy() const override { return slots() - static_cast<int>(idle_.size()); }
    void submit(const nlohmann::json& job) override {
        const int leader = pick_group(job.value("kind", "") == "reference");
        idle_.erase(leader);
        nlohmann::json j = job;
        j["rank"] = leader;
        send(j.dump(), leader, tag_job);
    }
    std::vector<nlohmann::json> events(double seconds) override;
    void interrupt() override {
        for (const int leader : groups_.leaders)
            if (!idle_.count(leader)) send("interrupt", leader, tag_interrupt);
    }
    void shutdown() override {
        if (stopped_) return;
        stopped_ = true;
        for (const int leader : groups_.leaders) send("stop", leader, tag_stop);
    }
    std::string describe() const override;

private:
    // A reference (the critical path) takes the widest idle group, any other job the narrowest.
    int pick_group(bool widest) const {
        auto best = idle_.begin();
        for (auto it = idle_.begin(); it != idle_.end(); ++it)
            if (widest ? it->second > best->second : it->second < best->second) best = it;
        return best->first;
    }
    WorkerGroups groups_;
    int threads_;
    std::map<int, int> idle_;  // leader rank -> its group's size
    bool stopped_ = false;
};

std::vector<nlohmann::json> MpiFarm::events(double seconds) {
    std::vector<nlohmann::json> out;
    const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
    while (true) {
        int flag = 0;
        MPI_Status st;
        MPI_Iprobe(MPI_ANY_SOURCE, tag_event, MPI_COMM_WORLD, &flag, &st);
        if (flag) {
            const nlohmann::json e = nlohmann::json::parse(receive(st.MPI_SOURCE, tag_event, &st));
            if (e.value("event", "") != "progress")
                idle_[st.MPI_SOURCE] = groups_.sizes[groups_.group_of(st.MPI_SOURCE)];
            out.push_back(e);
            continue;
        }
        if (!out.empty() || std::chrono::steady_clock::now() >= until) break;
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    return out;
}

std::string MpiFarm::describe() const {
    const std::string per_rank = " x " + std::to_string(threads_) + " thread(s)";
    if (groups_.ranks_per_run == 1)
        return std::to_string(groups_.leaders.size()) + " MPI worker rank(s)" + per_rank;
    size_t wide = 0;
    for (const int size : groups_.sizes) wide += size == groups_.ranks_per_run;
    const size_t alone = groups_.leaders.size() - wide;
    return std::to_string(wide) + " group(s) of " + std::to_string(groups_.ranks_per_run) +
           " MPI ranks, each run spread over its group" +
           (alone ? ", and " + std::to_string(alone) + " rank(s) alone" : std::string()) +
           per_rank + " per rank";
}

// A job's run spread over the ranks of a group, every rank executing the same job.
class GroupPlacement final : public Placement {
public:
    explicit GroupPlacement(MPI_Comm comm) : comm_(comm) {}
    void place(Simulation& sim) override {
        agree_prepared(false, "");
        sim = domain::spread(comm_, sim);
    }
    void failed_before_placing(const std::string& error) override {
        agree_prepared(true, error.empty() ? "(an error without a message)" : error);
    }

private:
    // Whether every rank prepared the run; a rank that did not sends its error to the others.
    void agree_prepared(bool failed, const std::string& error) {
        if (!domain::any_rank(comm_, failed)) return;
        std::string lines = domain::lines_of_every_rank(comm_, error);
        if (failed) return;  // this rank reports its own error
        for (char& c : lines)
            if (c == '\n') c = ' ';
        throw IoError("another rank of this run's group could not prepare it (group rank: its "
                      "error):" +
                      lines);
    }
    MPI_Comm comm_;
};

// Polled by the step loop of a leader's job (core/stop.hpp): has the scheduler asked it to stop?
bool scheduler_asks_to_stop() {
    int flag = 0;
    MPI_Status st;
    MPI_Iprobe(0, tag_interrupt, MPI_COMM_WORLD, &flag, &st);
    if (flag) receive(0, tag_interrupt, &st);
    return flag != 0;
}

// A group's first rank: takes each job from the scheduler, hands it to the group, and sends
// the events back.
void lead_group(const campaign::Spec& spec, MPI_Comm group, int size, int threads) {
    set_stop_poll(scheduler_asks_to_stop);
    GroupPlacement spread(group);
    Placement& placement = size > 1 ? spread : whole_run_here();
    while (true) {
        int tag = 0;
        const std::string text = wait_for_message(0, MPI_COMM_WORLD, &tag);
        if (tag == tag_interrupt) continue;  // it came after its job had ended
        for (int r = 1; r < size; ++r) send(text, r, tag, group);
        if (tag == tag_stop) return;
        execute_job(
            spec, nlohmann::json::parse(text), threads,
            [](const nlohmann::json& e) { send(e.dump(), 0, tag_event); }, placement);
    }
}

// Any other rank of a group: executes the leader's jobs with it, silently.
void follow_group(const campaign::Spec& spec, MPI_Comm group, int threads) {
    GroupPlacement placement(group);
    while (true) {
        int tag = 0;
        const std::string text = wait_for_message(0, group, &tag);
        if (tag == tag_stop) return;
        execute_job(
            spec, nlohmann::json::parse(text), threads, [](const nlohmann::json&) {}, placement);
    }
}

// The communicator of world rank `rank`'s group (MPI_COMM_NULL on rank 0). Collective.
MPI_Comm group_communicator(const WorkerGroups& groups, int rank) {
    MPI_Comm comm = MPI_COMM_NULL;
    const int color = rank == 0 ? MPI_UNDEFINED : static_cast<int>(groups.group_of(rank));
    MPI_Comm_split(MPI_COMM_WORLD, color, rank, &comm);
    return comm;
}

}  // namespace

size_t WorkerGroups::group_of(int rank) const {
    size_t g = 0;
    while (g + 1 < leaders.size() && leaders[g + 1] <= rank) ++g;
    return g;
}

WorkerGroups worker_groups(int ranks, int ranks_per_run) {
    const int workers = ranks - 1;
    if (ranks_per_run > workers)
        throw ConfigError("--ranks-per-run " + std::to_string(ranks_per_run) + ": mpirun -np " +
                          std::to_string(ranks) + " gives rank 0 to the scheduler and " +
                          std::to_string(workers) + " rank(s) to the runs, fewer than one group; " +
                          "start at least " + std::to_string(ranks_per_run + 1) + " ranks");
    WorkerGroups g;
    g.ranks_per_run = ranks_per_run;
    for (int first = 1; first < ranks;) {
        const int size = ranks - first >= ranks_per_run ? ranks_per_run : 1;
        g.leaders.push_back(first);
        g.sizes.push_back(size);
        first += size;
    }
    return g;
}

std::unique_ptr<Farm> mpi_farm(const WorkerGroups& groups, int threads) {
    (void)group_communicator(groups, 0);
    return std::make_unique<MpiFarm>(groups, threads);
}

void mpi_worker_loop(const campaign::Spec& spec, const WorkerGroups& groups, int threads) {
    int rank = 0;
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    MPI_Comm group = group_communicator(groups, rank);
    const size_t g = groups.group_of(rank);
    if (rank == groups.leaders[g])
        lead_group(spec, group, groups.sizes[g], threads);
    else
        follow_group(spec, group, threads);
    MPI_Comm_free(&group);
}

}  // namespace gouge::farm
