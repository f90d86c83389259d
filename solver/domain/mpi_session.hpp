#pragma once
// MPI for a program that may or may not run under mpirun: initialised only when a launcher
// started the process (Open MPI, MPICH or PMIx set their environment), so that a plain `dem run`
// never touches MPI. Finalised when the session ends.

#include <mpi.h>

#include <string>

namespace gouge::domain {

class MpiSession {
public:
    MpiSession(int& argc, char**& argv);
    ~MpiSession();
    MpiSession(const MpiSession&) = delete;
    MpiSession& operator=(const MpiSession&) = delete;

    int rank() const { return rank_; }
    int size() const { return size_; }
    bool active() const { return active_; }
    // Ends every rank at once with this exit code: for an error that only this rank met while
    // the others may wait for it.
    [[noreturn]] void abort(int code);
    // domain::lines_of_every_rank over MPI_COMM_WORLD (below); just `line` without mpirun.
    std::string lines_of_every_rank(const std::string& line) const;

private:
    bool active_ = false;
    int rank_ = 0, size_ = 1;
};

// Whether a launcher (mpirun) started this process.
bool launched_by_mpirun();

// Every rank's line for one failure they all met (collective over `comm`): on its rank 0, that
// rank's line, then each other rank's that differs from it, as "[rank r] line"; elsewhere empty.
std::string lines_of_every_rank(MPI_Comm comm, const std::string& line);

}  // namespace gouge::domain
