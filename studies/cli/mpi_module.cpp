// Plateau command line — the "mpi" module (cli/mpi_module.h): the MPI calls of cli/mpi_session.h.
// The C API only: skip Open MPI's / MPICH's deprecated C++ bindings.
#define OMPI_SKIP_MPICXX 1
#define MPICH_SKIP_MPICXX 1
#include "cli/mpi_module.h"

#include <mpi.h>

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

template <class T>
std::vector<T> gather(const std::vector<T>& mine, int rank, int size) {
    const int n = int(mine.size());
    std::vector<int> counts(static_cast<size_t>(size), 0), displs(static_cast<size_t>(size), 0);
    MPI_Gather(&n, 1, MPI_INT, counts.data(), 1, MPI_INT, 0, MPI_COMM_WORLD);
    std::vector<T> all;
    if (rank == 0) {
        long total = 0;
        for (int r = 0; r < size; ++r) displs[size_t(r)] = int(total), total += counts[size_t(r)];
        all.resize(size_t(total));
    }
    MPI_Gatherv(mine.data(), n, mpi_type<T>(), all.data(), counts.data(), displs.data(), mpi_type<T>(), 0,
                MPI_COMM_WORLD);
    return all;
}

std::vector<float> gather_floats(const std::vector<float>& mine, int rank, int size) {
    return gather(mine, rank, size);
}
std::vector<double> gather_doubles(const std::vector<double>& mine, int rank, int size) {
    return gather(mine, rank, size);
}

void send_floats(const std::vector<float>& data, int to, int tag) {
    const long n = long(data.size());
    MPI_Send(&n, 1, MPI_LONG, to, tag, MPI_COMM_WORLD);
    MPI_Send(data.data(), int(n), MPI_FLOAT, to, tag, MPI_COMM_WORLD);
}

std::vector<float> recv_floats(int from, int tag) {
    std::vector<float> out;
    long n = 0;
    MPI_Recv(&n, 1, MPI_LONG, from, tag, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    out.resize(size_t(n));
    MPI_Recv(out.data(), int(n), MPI_FLOAT, from, tag, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    return out;
}

std::vector<std::int64_t> broadcast(const std::vector<std::int64_t>& from_root) {
    std::vector<std::int64_t> v = from_root;
    long n = long(v.size());
    MPI_Bcast(&n, 1, MPI_LONG, 0, MPI_COMM_WORLD);
    v.resize(size_t(n));
    MPI_Bcast(v.data(), int(n), MPI_INT64_T, 0, MPI_COMM_WORLD);
    return v;
}

double wtime() { return MPI_Wtime(); }

const MpiModule kTable = {&mpi_init,    &mpi_finalize, &mpi_abort, &gather_floats, &gather_doubles,
                          &send_floats, &recv_floats,  &broadcast, &wtime};

}  // namespace

}  // namespace plateau::cli::mpi

PLATEAU_MODULE_EXPORT(mpi, plateau::cli::mpi::MpiModule, plateau::cli::mpi::kTable)
