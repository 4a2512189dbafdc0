// Plateau command line — the table of the "mpi" module (common/module.h), loaded only when the
// process was started by an MPI launcher (cli/mpi_session.h).
#pragma once

#include <cstdint>
#include <vector>

namespace plateau::cli::mpi {

struct MpiModule {
    static constexpr std::uint32_t kAbi = 2;
    /// MPI_Init, then this rank and the number of ranks.
    void (*init)(int* argc, char*** argv, int* rank, int* size);
    void (*finalize)();
    void (*abort)(int status);
    /// The transfers of cli/mpi_session.h (gathers are called with more than one rank). Lengths
    /// travel as 64-bit integers and data in pieces that fit MPI's int counts.
    std::vector<float> (*gather_floats)(const std::vector<float>& mine, int rank, int size);
    std::vector<double> (*gather_doubles)(const std::vector<double>& mine, int rank, int size);
    std::vector<std::int64_t> (*gather_int64s)(const std::vector<std::int64_t>& mine, int rank, int size);
    void (*send_floats)(const std::vector<float>& data, int to, int tag);
    std::vector<float> (*recv_floats)(int from, int tag);
    void (*send_int64s)(const std::vector<std::int64_t>& data, int to, int tag);
    std::vector<std::int64_t> (*recv_int64s)(int from, int tag);
    std::vector<std::int64_t> (*broadcast)(const std::vector<std::int64_t>& from_root);
    double (*wtime)();
};

}  // namespace plateau::cli::mpi
