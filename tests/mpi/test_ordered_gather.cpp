// Sums across ranks in the 1-rank order (solver/domain/ordered_gather.hpp): the same bits as the
// serial sum of one rank, at any rank count, where a reduction of partial sums would not be.
#include "domain/ordered_gather.hpp"

#include <gtest/gtest.h>
#include <mpi.h>

#include <cmath>
#include <cstring>
#include <stdexcept>

using namespace gouge;

namespace {

int rank_of(MPI_Comm c) {
    int r = 0;
    MPI_Comm_rank(c, &r);
    return r;
}
int size_of(MPI_Comm c) {
    int n = 1;
    MPI_Comm_size(c, &n);
    return n;
}

// Terms whose sum depends on its order: large and small magnitudes of both signs.
Vec3 term(std::int64_t k) {
    const double big = (k % 7 == 0) ? 1e16 : (k % 7 == 3 ? -1e16 : 1.0);
    return Vec3(big + 0.1 * static_cast<double>(k), std::sin(static_cast<double>(k)) * 1e8,
                1.0 / (1.0 + static_cast<double>(k)));
}

bool same_bits(double a, double b) {
    return std::memcmp(&a, &b, sizeof a) == 0;
}

// The keys of this rank: scattered over the ranks out of order, as particles are after they have
// moved between slabs.
std::vector<std::int64_t> my_keys(int count) {
    const int r = rank_of(MPI_COMM_WORLD), n = size_of(MPI_COMM_WORLD);
    std::vector<std::int64_t> keys;
    for (std::int64_t k = count - 1; k >= 0; --k)
        if ((k * 2654435761LL) % n == r) keys.push_back(k);
    return keys;
}

}  // namespace

TEST(OrderedGather, GathersEveryRanksValuesInKeyOrder) {
    const std::vector<std::int64_t> keys = my_keys(50);
    std::vector<double> values;
    for (std::int64_t k : keys) values.insert(values.end(), {double(k), -double(k)});
    std::vector<std::int64_t> all;
    const std::vector<double> out = domain::gather_in_order(MPI_COMM_WORLD, keys, values, 2, &all);
    ASSERT_EQ(all.size(), 50u);
    ASSERT_EQ(out.size(), 100u);
    for (std::int64_t k = 0; k < 50; ++k) {
        EXPECT_EQ(all[static_cast<size_t>(k)], k);
        EXPECT_EQ(out[static_cast<size_t>(2 * k)], double(k));
        EXPECT_EQ(out[static_cast<size_t>(2 * k + 1)], -double(k));
    }
}

TEST(OrderedGather, ASumHasTheBitsOfTheSerialSum) {
    const int count = 1000;
    Vec3 serial = Vec3::Zero();
    for (std::int64_t k = 0; k < count; ++k) serial += term(k);
    const std::vector<std::int64_t> keys = my_keys(count);
    std::vector<Vec3> values;
    for (std::int64_t k : keys) values.push_back(term(k));
    const Vec3 s = domain::sum_in_order(MPI_COMM_WORLD, keys, values);
    for (int c = 0; c < 3; ++c) EXPECT_TRUE(same_bits(s[c], serial[c])) << c;
    // The test can fail: a sum of the ranks' partial sums differs from the serial one here.
    if (size_of(MPI_COMM_WORLD) > 1) {
        Vec3 partial = Vec3::Zero();
        for (const Vec3& v : values) partial += v;
        Vec3 reduced;
        MPI_Allreduce(partial.data(), reduced.data(), 3, MPI_DOUBLE, MPI_SUM, MPI_COMM_WORLD);
        EXPECT_FALSE(same_bits(reduced[0], serial[0]) && same_bits(reduced[1], serial[1]) &&
                     same_bits(reduced[2], serial[2]));
    }
}

TEST(OrderedGather, AKeyHeldTwiceIsAnError) {
    // On two ranks or more every rank holds key 7; on one, it holds it twice.
    const std::vector<std::int64_t> keys = size_of(MPI_COMM_WORLD) > 1
                                               ? std::vector<std::int64_t>{7}
                                               : std::vector<std::int64_t>{7, 7};
    const std::vector<double> values(keys.size(), 1.0);
    EXPECT_THROW(domain::gather_in_order(MPI_COMM_WORLD, keys, values, 1), std::logic_error);
    // Values that do not match the keys: refused on each rank before anything is sent.
    EXPECT_THROW(domain::gather_in_order(MPI_COMM_WORLD, keys, {1.0, 2.0, 3.0}, 1),
                 std::logic_error);
}

TEST(OrderedGather, CountsMaximaAndOrAreExactReductions) {
    const int r = rank_of(MPI_COMM_WORLD), n = size_of(MPI_COMM_WORLD);
    EXPECT_EQ(domain::sum_counts(MPI_COMM_WORLD, r + 1), std::int64_t(n) * (n + 1) / 2);
    EXPECT_EQ(domain::max_over_ranks(MPI_COMM_WORLD, r == 0 ? 41 : r), std::max(41, n - 1));
    EXPECT_EQ(domain::any_rank(MPI_COMM_WORLD, r == n - 1), true);
    EXPECT_EQ(domain::any_rank(MPI_COMM_WORLD, false), false);
}
