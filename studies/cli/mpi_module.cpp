// Plateau command line — the "mpi" module (cli/mpi_module.h): the MPI calls of cli/mpi_session.h.
// The C API only: skip Open MPI's / MPICH's deprecated C++ bindings.
#define OMPI_SKIP_MPICXX 1
#define MPICH_SKIP_MPICXX 1
#include <mpi.h>

#include <algorithm>
#include <cstdlib>

#include "cli/mpi_module.h"
#include "common/module.h"

namespace plateau::cli::mpi {

namespace {

void mpi_init(int* argc, char*** argv, int* rank, int* size) {
    MPI_Init(argc, argv);
    MPI_Comm_rank(MPI_COMM_WORLD, rank);
    MPI_Comm_size(MPI_COMM_WORLD, size);
}

void mpi_finalize() { MPI_Finalize(); }

void mpi_abort(int status) { MPI_Abort(MPI_COMM_WORLD, status); }

template <class T>
MPI_Datatype mpi_type();
template <>
MPI_Datatype mpi_type<float>() {
    return MPI_FLOAT;
}
template <>
MPI_Datatype mpi_type<double>() {
    return MPI_DOUBLE;
}
template <>
MPI_Datatype mpi_type<std::int64_t>() {
    return MPI_INT64_T;
}

// Messages of any length: MPI counts are int, so a buffer travels as its 64-bit length and
// then in pieces of at most kChunk elements (a 4K spectral render with AOVs is ~3.4e9 floats).
// PLATEAU_TEST_MPI_CHUNK makes the pieces small, so tests cross piece boundaries on small images.
const std::int64_t kChunk = [] {
    const char* v = std::getenv("PLATEAU_TEST_MPI_CHUNK");
    const long long n = v ? std::atoll(v) : 0;
    return n > 0 ? std::int64_t(n) : std::int64_t(1) << 28;
}();

template <class T>
void send_all(const std::vector<T>& data, int to, int tag) {
    const std::int64_t n = std::int64_t(data.size());
    MPI_Send(&n, 1, MPI_INT64_T, to, tag, MPI_COMM_WORLD);
    for (std::int64_t at = 0; at < n; at += kChunk)
        MPI_Send(data.data() + at, int(std::min(kChunk, n - at)), mpi_type<T>(), to, tag, MPI_COMM_WORLD);
}

template <class T>
void recv_all(std::vector<T>& out, int from, int tag, size_t offset) {
    std::int64_t n = 0;
    MPI_Recv(&n, 1, MPI_INT64_T, from, tag, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    out.resize(offset + size_t(n));
    for (std::int64_t at = 0; at < n; at += kChunk)
        MPI_Recv(out.data() + offset + at, int(std::min(kChunk, n - at)), mpi_type<T>(), from, tag, MPI_COMM_WORLD,
                 MPI_STATUS_IGNORE);
}

template <class T>
std::vector<T> gather(const std::vector<T>& mine, int rank, int size) {
    constexpr int kTag = 7001;
    if (rank != 0) {
        send_all(mine, 0, kTag);
        return {};
    }
    std::vector<T> all = mine;
    for (int r = 1; r < size; ++r) recv_all(all, r, kTag, all.size());
    return all;
}

std::vector<float> gather_floats(const std::vector<float>& mine, int rank, int size) {
    return gather(mine, rank, size);
}
std::vector<double> gather_doubles(const std::vector<double>& mine, int rank, int size) {
    return gather(mine, rank, size);
}
std::vector<std::int64_t> gather_int64s(const std::vector<std::int64_t>& mine, int rank, int size) {
    return gather(mine, rank, size);
}

void send_floats(const std::vector<float>& data, int to, int tag) { send_all(data, to, tag); }
void send_int64s(const std::vector<std::int64_t>& data, int to, int tag) { send_all(data, to, tag); }

std::vector<float> recv_floats(int from, int tag) {
    std::vector<float> out;
    recv_all(out, from, tag, 0);
    return out;
}
std::vector<std::int64_t> recv_int64s(int from, int tag) {
    std::vector<std::int64_t> out;
    recv_all(out, from, tag, 0);
    return out;
}

std::vector<std::int64_t> broadcast(const std::vector<std::int64_t>& from_root) {
    std::vector<std::int64_t> v = from_root;
    std::int64_t n = std::int64_t(v.size());
    MPI_Bcast(&n, 1, MPI_INT64_T, 0, MPI_COMM_WORLD);
    v.resize(size_t(n));
    for (std::int64_t at = 0; at < n; at += kChunk)
        MPI_Bcast(v.data() + at, int(std::min(kChunk, n - at)), MPI_INT64_T, 0, MPI_COMM_WORLD);
    return v;
}

double wtime() { return MPI_Wtime(); }

const MpiModule kTable = {&mpi_init,    &mpi_finalize, &mpi_abort,   &gather_floats, &gather_doubles,
                          &gather_int64s, &send_floats, &recv_floats, &send_int64s,  &recv_int64s,
                          &broadcast,   &wtime};

}  // namespace

}  // namespace plateau::cli::mpi

PLATEAU_MODULE_EXPORT(mpi, plateau::cli::mpi::MpiModule, plateau::cli::mpi::kTable)
