#include "domain/mpi_session.hpp"

#include <mpi.h>

#include <cstdlib>
#include <vector>

namespace gouge::domain {

bool launched_by_mpirun() {
    for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_RANK"})
        if (std::getenv(name)) return true;
    return false;
}

MpiSession::MpiSession(int& argc, char**& argv) {
    if (!launched_by_mpirun()) return;
    int provided = 0;
    MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided);
    active_ = true;
    MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
    MPI_Comm_size(MPI_COMM_WORLD, &size_);
}

MpiSession::~MpiSession() {
    if (active_) MPI_Finalize();
}

std::string MpiSession::lines_of_every_rank(const std::string& line) const {
    if (!active_ || size_ == 1) return line;
    return domain::lines_of_every_rank(MPI_COMM_WORLD, line);
}

std::string lines_of_every_rank(MPI_Comm comm, const std::string& line) {
    int rank = 0, size = 1;
    MPI_Comm_rank(comm, &rank);
    MPI_Comm_size(comm, &size);
    const int length = static_cast<int>(line.size());
    std::vector<int> lengths(static_cast<size_t>(size));
    MPI_Gather(&length, 1, MPI_INT, lengths.data(), 1, MPI_INT, 0, comm);
    std::vector<int> at(static_cast<size_t>(size), 0);
    for (size_t r = 1; r < at.size(); ++r) at[r] = at[r - 1] + lengths[r - 1];
    std::string all(rank == 0 ? static_cast<size_t>(at.back() + lengths.back()) : 0, '\0');
    MPI_Gatherv(line.data(), length, MPI_CHAR, all.data(), lengths.data(), at.data(), MPI_CHAR, 0,
                comm);
    if (rank != 0) return "";
    std::string out = line;
    for (int r = 1; r < size; ++r) {
        const std::string other = all.substr(static_cast<size_t>(at[static_cast<size_t>(r)]),
                                             static_cast<size_t>(lengths[static_cast<size_t>(r)]));
        if (other != line) out += "\n[rank " + std::to_string(r) + "] " + other;
    }
    return out;
}

void MpiSession::abort(int code) {
    if (active_ && size_ > 1) MPI_Abort(MPI_COMM_WORLD, code);
    std::exit(code);
}

}  // namespace gouge::domain
