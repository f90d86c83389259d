#include "domain/ordered_gather.hpp"

#include "domain/traffic.hpp"

#include <algorithm>
#include <numeric>
#include <stdexcept>
#include <string>

namespace gouge::domain {

namespace {

int ranks_of(MPI_Comm comm) {
    int ranks = 1;
    MPI_Comm_size(comm, &ranks);
    return ranks;
}

// Counts and displacements of an MPI_Allgatherv whose rank r sends counts[r] items.
std::vector<int> displacements(const std::vector<int>& counts) {
    std::vector<int> d(counts.size(), 0);
    for (size_t r = 1; r < counts.size(); ++r) d[r] = d[r - 1] + counts[r - 1];
    return d;
}

std::vector<int> scaled(std::vector<int> v, int by) {
    for (int& x : v) x *= by;
    return v;
}

}  // namespace

std::vector<double> gather_in_order(MPI_Comm comm, const std::vector<std::int64_t>& keys,
                                    const std::vector<double>& values, int width,
                                    std::vector<std::int64_t>* keys_out) {
    if (values.size() != keys.size() * static_cast<size_t>(width))
        throw std::logic_error("gather_in_order: " + std::to_string(values.size()) +
                               " values for " + std::to_string(keys.size()) + " keys of width " +
                               std::to_string(width));
    const int ranks = ranks_of(comm);
    const int mine = static_cast<int>(keys.size());
    std::vector<int> counts(static_cast<size_t>(ranks), 0);
    MPI_Allgather(&mine, 1, MPI_INT, counts.data(), 1, MPI_INT, comm);
    count_to_every_rank(ranks,
                        static_cast<std::int64_t>(sizeof(int) + sizeof(std::int64_t) * keys.size() +
                                                  sizeof(double) * values.size()));
    const int total = std::accumulate(counts.begin(), counts.end(), 0);
    std::vector<std::int64_t> all_keys(static_cast<size_t>(total));
    std::vector<double> all_values(static_cast<size_t>(total) * static_cast<size_t>(width));
    MPI_Allgatherv(keys.data(), mine, MPI_INT64_T, all_keys.data(), counts.data(),
                   displacements(counts).data(), MPI_INT64_T, comm);
    const std::vector<int> value_counts = scaled(counts, width);
    MPI_Allgatherv(values.data(), mine * width, MPI_DOUBLE, all_values.data(), value_counts.data(),
                   displacements(value_counts).data(), MPI_DOUBLE, comm);
    std::vector<int> order(static_cast<size_t>(total));
    std::iota(order.begin(), order.end(), 0);
    std::sort(order.begin(), order.end(), [&](int a, int b) {
        return all_keys[static_cast<size_t>(a)] < all_keys[static_cast<size_t>(b)];
    });
    std::vector<double> out(all_values.size());
    for (int k = 0; k < total; ++k) {
        const size_t from = static_cast<size_t>(order[static_cast<size_t>(k)]);
        if (k > 0 && all_keys[from] == all_keys[static_cast<size_t>(order[k - 1])])
            throw std::logic_error("gather_in_order: key " + std::to_string(all_keys[from]) +
                                   " comes from two ranks");
        std::copy_n(all_values.begin() + static_cast<std::ptrdiff_t>(from * width), width,
                    out.begin() + static_cast<std::ptrdiff_t>(static_cast<size_t>(k) * width));
    }
    if (keys_out) {
        keys_out->resize(static_cast<size_t>(total));
        for (int k = 0; k < total; ++k)
            (*keys_out)[static_cast<size_t>(k)] = all_keys[static_cast<size_t>(order[k])];
    }
    return out;
}

Vec3 sum_in_order(MPI_Comm comm, const std::vector<std::int64_t>& keys,
                  const std::vector<Vec3>& values) {
    std::vector<double> flat(3 * values.size());
    for (size_t k = 0; k < values.size(); ++k)
        for (int c = 0; c < 3; ++c) flat[3 * k + static_cast<size_t>(c)] = values[k][c];
    const std::vector<double> all = gather_in_order(comm, keys, flat, 3);
    Vec3 s = Vec3::Zero();
    for (size_t k = 0; k < all.size(); k += 3) s += Vec3(all[k], all[k + 1], all[k + 2]);
    return s;
}

std::int64_t sum_counts(MPI_Comm comm, std::int64_t local) {
    std::int64_t out = 0;
    MPI_Allreduce(&local, &out, 1, MPI_INT64_T, MPI_SUM, comm);
    count_to_every_rank(ranks_of(comm), sizeof local);
    return out;
}

std::int64_t max_over_ranks(MPI_Comm comm, std::int64_t local) {
    std::int64_t out = 0;
    MPI_Allreduce(&local, &out, 1, MPI_INT64_T, MPI_MAX, comm);
    count_to_every_rank(ranks_of(comm), sizeof local);
    return out;
}

bool any_rank(MPI_Comm comm, bool local) {
    int in = local ? 1 : 0, out = 0;
    MPI_Allreduce(&in, &out, 1, MPI_INT, MPI_LOR, comm);
    count_to_every_rank(ranks_of(comm), sizeof in);
    return out != 0;
}

}  // namespace gouge::domain
