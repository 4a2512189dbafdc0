// Plateau command line — running under MPI (`mpirun -np K plateau render|study ...`).
//
// The same binary runs as one process without mpirun: MPI is initialised only when the
// process was started by an MPI launcher (Open MPI / PMIx / PMI environment variables), and
// only in builds with MPI (CMake option PLATEAU_WITH_MPI, on when MPI is found). Rank 0 writes
// every file and prints the report; the other ranks compute and send. Any rank that fails
// prints its error (prefixed with its rank) and aborts the whole run with status 2, so a run
// never hangs on a dead rank.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace plateau::cli::mpi {

/// Initialises MPI when launched by mpirun (call first in main).
void init(int* argc, char*** argv);
/// Finalises MPI (at normal exit).
void finalize();
bool active();
int rank();
int size();
bool is_root();
/// "" without MPI, " (rank 1 of 3)" with.
std::string rank_tag();
/// Prints "plateau<where><rank tag>: error: <message>" and ends the run: MPI_Abort(status)
/// under MPI with more than one rank, std::exit(status) otherwise.
[[noreturn]] void fail(const std::string& where, const std::string& message, int status);

/// Rank 0 receives every rank's values (in rank order, its own first); other ranks send theirs.
/// Returns the concatenation on rank 0 (empty elsewhere). Lengths travel as 64-bit counts and
/// the data in pieces of 2^28 elements, so no buffer is too large for MPI's int counts.
std::vector<float> gather_floats(const std::vector<float>& mine);
std::vector<double> gather_doubles(const std::vector<double>& mine);
std::vector<std::int64_t> gather_int64s(const std::vector<std::int64_t>& mine);
/// Point-to-point: rank `to` receives what rank `from` sends (tag by purpose), any length.
void send_floats(const std::vector<float>& data, int to, int tag);
std::vector<float> recv_floats(int from, int tag);
void send_int64s(const std::vector<std::int64_t>& data, int to, int tag);
std::vector<std::int64_t> recv_int64s(int from, int tag);
/// Rank 0's value of a list of integers on every rank.
std::vector<std::int64_t> broadcast(const std::vector<std::int64_t>& from_root);
/// Wall-clock seconds (MPI_Wtime under MPI).
double wtime();

}  // namespace plateau::cli::mpi
