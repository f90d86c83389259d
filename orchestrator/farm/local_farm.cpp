#include "farm/executor.hpp"
#include "farm/farm.hpp"

#include <chrono>
#include <condition_variable>
#include <deque>
#include <mutex>
#include <thread>

namespace gouge::farm {

namespace {

class LocalFarm final : public Farm {
public:
    LocalFarm(const campaign::Spec& spec, int jobs, int threads) : spec_(spec), threads_(threads) {
        for (int k = 0; k < jobs; ++k) workers_.emplace_back([this] { work(); });
    }
    ~LocalFarm() override { shutdown(); }
    int slots() const override { return static_cast<int>(workers_.size()); }
    int busy() const override {
        std::lock_guard<std::mutex> l(m_);
        return busy_ + static_cast<int>(queue_.size());
    }
    void submit(const nlohmann::json& job) override {
        {
            std::lock_guard<std::mutex> l(m_);
            queue_.push_back(job);
        }
        cv_.notify_one();
    }
    std::vector<nlohmann::json> events(double seconds) override {
        std::unique_lock<std::mutex> l(m_);
        ev_cv_.wait_for(l, std::chrono::duration<double>(seconds),
                        [&] { return !events_.empty(); });
        std::vector<nlohmann::json> out(events_.begin(), events_.end());
        events_.clear();
        return out;
    }
    void shutdown() override {
        {
            std::lock_guard<std::mutex> l(m_);
            stop_ = true;
        }
        cv_.notify_all();
        for (auto& w : workers_)
            if (w.joinable()) w.join();
    }
    std::string describe() const override {
        return std::to_string(workers_.size()) + " local job(s) x " + std::to_string(threads_) +
               " thread(s)";
    }

private:
    void work() {
        while (true) {
            nlohmann::json job;
            {
                std::unique_lock<std::mutex> l(m_);
                cv_.wait(l, [&] { return stop_ || !queue_.empty(); });
                if (stop_ && queue_.empty()) return;
                job = queue_.front();
                queue_.pop_front();
                ++busy_;
            }
            execute_job(spec_, job, threads_, [this](const nlohmann::json& e) {
                std::lock_guard<std::mutex> l(m_);
                if (e.value("event", "") != "progress") --busy_;
                events_.push_back(e);
                ev_cv_.notify_all();
            });
        }
    }
    const campaign::Spec& spec_;
    int threads_;
    mutable std::mutex m_;
    std::condition_variable cv_, ev_cv_;
    std::deque<nlohmann::json> queue_, events_;
    std::vector<std::thread> workers_;
    int busy_ = 0;
    bool stop_ = false;
};

}  // namespace

std::unique_ptr<Farm> local_farm(const campaign::Spec& spec, int jobs, int threads) {
    return std::make_unique<LocalFarm>(spec, jobs, threads);
}

}  // namespace gouge::farm
