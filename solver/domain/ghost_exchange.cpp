#include "domain/ghost_exchange.hpp"

#include "domain/ordered_gather.hpp"
#include "domain/traffic.hpp"

#include <stdexcept>
#include <vector>

namespace gouge::domain {

namespace {

constexpr int values_per_ghost = 9;  // x, v, w
constexpr int tag_ghosts = 71;

void pack(const Particles& p, const std::vector<Index>& which, std::vector<double>& out) {
    out.resize(which.size() * values_per_ghost);
    double* o = out.data();
    for (Index i : which) {
        for (int c = 0; c < 3; ++c) *o++ = p.x(c, i);
        for (int c = 0; c < 3; ++c) *o++ = p.v(c, i);
        for (int c = 0; c < 3; ++c) *o++ = p.w(c, i);
    }
}

void unpack(const std::vector<double>& in, const std::vector<Index>& which, Particles& p) {
    const double* o = in.data();
    for (Index i : which) {
        for (int c = 0; c < 3; ++c) p.x(c, i) = *o++;
        for (int c = 0; c < 3; ++c) p.v(c, i) = *o++;
        for (int c = 0; c < 3; ++c) p.w(c, i) = *o++;
    }
}

}  // namespace

void exchange_ghosts(MPI_Comm comm, const Subdomain& sub, Particles& p) {
    const size_t n = sub.neighbours.size();
    std::vector<std::vector<double>> out(n), in(n);
    std::vector<MPI_Request> requests;
    requests.reserve(2 * n);
    for (size_t k = 0; k < n; ++k) {
        const Neighbour& nb = sub.neighbours[k];
        in[k].resize(nb.receive.size() * values_per_ghost);
        requests.emplace_back();
        MPI_Irecv(in[k].data(), static_cast<int>(in[k].size()), MPI_DOUBLE, nb.rank, tag_ghosts,
                  comm, &requests.back());
    }
    for (size_t k = 0; k < n; ++k) {
        const Neighbour& nb = sub.neighbours[k];
        pack(p, nb.send, out[k]);
        count_sent(static_cast<std::int64_t>(out[k].size() * sizeof(double)), 1);
        requests.emplace_back();
        MPI_Isend(out[k].data(), static_cast<int>(out[k].size()), MPI_DOUBLE, nb.rank, tag_ghosts,
                  comm, &requests.back());
    }
    std::vector<MPI_Status> statuses(requests.size());
    MPI_Waitall(static_cast<int>(requests.size()), requests.data(), statuses.data());
    for (size_t k = 0; k < n; ++k) {
        int got = 0;
        MPI_Get_count(&statuses[k], MPI_DOUBLE, &got);
        if (static_cast<size_t>(got) != in[k].size())
            throw std::logic_error("exchange_ghosts: rank " + std::to_string(sub.rank) +
                                   " expected " + std::to_string(in[k].size()) +
                                   " values from rank " + std::to_string(sub.neighbours[k].rank) +
                                   ", got " + std::to_string(got));
        unpack(in[k], sub.neighbours[k].receive, p);
    }
}

Mat3X gather_owned(MPI_Comm comm, const Subdomain& sub, const Mat3X& local) {
    std::vector<std::int64_t> keys;
    std::vector<double> values;
    for (Index l = 0; l < sub.local_count(); ++l) {
        if (!sub.owns(l)) continue;
        keys.push_back(sub.global[static_cast<size_t>(l)]);
        for (int c = 0; c < 3; ++c) values.push_back(local(c, l));
    }
    const std::vector<double> all = gather_in_order(comm, keys, values, 3);
    if (all.size() != 3 * static_cast<size_t>(sub.whole_count))
        throw std::logic_error("gather_owned: " + std::to_string(all.size() / 3) +
                               " particles owned over the ranks, the run has " +
                               std::to_string(sub.whole_count));
    Mat3X out(3, sub.whole_count);
    std::copy(all.begin(), all.end(), out.data());
    return out;
}

}  // namespace gouge::domain
