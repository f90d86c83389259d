#include "farm/mpi_farm.hpp"

#include "core/stop.hpp"
#include "farm/executor.hpp"

#include <mpi.h>

#include <chrono>
#include <set>
#include <thread>

namespace gouge::farm {

namespace {

constexpr int tag_job = 1, tag_event = 2, tag_stop = 3, tag_interrupt = 4;

void send(const std::string& text, int to, int tag) {
    MPI_Send(text.data(), static_cast<int>(text.size()), MPI_CHAR, to, tag, MPI_COMM_WORLD);
}

std::string receive(int from, int tag, MPI_Status* status) {
    MPI_Status probe;
    MPI_Probe(from, tag, MPI_COMM_WORLD, &probe);
    int size = 0;
    MPI_Get_count(&probe, MPI_CHAR, &size);
    std::string text(static_cast<size_t>(size), '\0');
    MPI_Recv(text.data(), size, MPI_CHAR, probe.MPI_SOURCE, probe.MPI_TAG, MPI_COMM_WORLD, status);
    return text;
}

class MpiFarm final : public Farm {
public:
    MpiFarm(int ranks, int threads) : ranks_(ranks), threads_(threads) {
        for (int r = 1; r < ranks; ++r) idle_.insert(r);
    }
    int slots() const override { return ranks_ - 1; }
    int busy() const override { return ranks_ - 1 - static_cast<int>(idle_.size()); }
    void submit(const nlohmann::json& job) override {
        const int rank = *idle_.begin();
        idle_.erase(idle_.begin());
        nlohmann::json j = job;
        j["rank"] = rank;
        send(j.dump(), rank, tag_job);
    }
    std::vector<nlohmann::json> events(double seconds) override {
        std::vector<nlohmann::json> out;
        const auto until =
            std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
        while (true) {
            int flag = 0;
            MPI_Status st;
            MPI_Iprobe(MPI_ANY_SOURCE, tag_event, MPI_COMM_WORLD, &flag, &st);
            if (flag) {
                const nlohmann::json e =
                    nlohmann::json::parse(receive(st.MPI_SOURCE, tag_event, &st));
                if (e.value("event", "") != "progress") idle_.insert(st.MPI_SOURCE);
                out.push_back(e);
                continue;
            }
            if (!out.empty() || std::chrono::steady_clock::now() >= until) break;
            std::this_thread::sleep_for(std::chrono::milliseconds(20));
        }
        return out;
    }
    void interrupt() override {
        for (int r = 1; r < ranks_; ++r)
            if (!idle_.count(r)) send("interrupt", r, tag_interrupt);
    }
    void shutdown() override {
        if (stopped_) return;
        stopped_ = true;
        for (int r = 1; r < ranks_; ++r) send("stop", r, tag_stop);
    }
    std::string describe() const override {
        return std::to_string(ranks_ - 1) + " MPI worker rank(s) x " + std::to_string(threads_) +
               " thread(s)";
    }

private:
    int ranks_, threads_;
    std::set<int> idle_;
    bool stopped_ = false;
};

}  // namespace

std::unique_ptr<Farm> mpi_farm(int ranks, int threads) {
    return std::make_unique<MpiFarm>(ranks, threads);
}

namespace {
// Polled by the step loop of a worker's job (core/stop.hpp): has the scheduler asked it to stop?
bool scheduler_asks_to_stop() {
    int flag = 0;
    MPI_Status st;
    MPI_Iprobe(0, tag_interrupt, MPI_COMM_WORLD, &flag, &st);
    if (flag) receive(0, tag_interrupt, &st);
    return flag != 0;
}
}  // namespace

void mpi_worker_loop(const campaign::Spec& spec, int threads) {
    set_stop_poll(scheduler_asks_to_stop);
    while (true) {
        MPI_Status st;
        MPI_Probe(0, MPI_ANY_TAG, MPI_COMM_WORLD, &st);
        const std::string text = receive(0, st.MPI_TAG, &st);
        if (st.MPI_TAG == tag_stop) return;
        if (st.MPI_TAG == tag_interrupt) continue;  // it came after its job had ended
        const nlohmann::json job = nlohmann::json::parse(text);
        execute_job(spec, job, threads,
                    [](const nlohmann::json& e) { send(e.dump(), 0, tag_event); });
    }
}

}  // namespace gouge::farm
