#include "cli/mpi_session.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>

#include "common/error.h"

#ifdef PLATEAU_HAVE_MPI
// The C API only: skip Open MPI's / MPICH's deprecated C++ bindings.
#define OMPI_SKIP_MPICXX 1
#define MPICH_SKIP_MPICXX 1
#include <mpi.h>
#endif

namespace plateau::cli::mpi {

namespace {
bool g_active = false;
int g_rank = 0, g_size = 1;

bool launched_by_mpirun() {
    for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_SIZE", "PMI_RANK", "MPI_LOCALNRANKS"})
        if (std::getenv(v)) return true;
    return false;
}
}  // namespace

void init(int* argc, char*** argv) {
#ifdef PLATEAU_HAVE_MPI
    if (!launched_by_mpirun()) return;
    MPI_Init(argc, argv);
    g_active = true;
    MPI_Comm_rank(MPI_COMM_WORLD, &g_rank);
    MPI_Comm_size(MPI_COMM_WORLD, &g_size);
#else
    (void)argc, (void)argv;
    if (launched_by_mpirun())
        std::fprintf(stderr,
                     "plateau: warning: started by mpirun, but this build has no MPI (PLATEAU_WITH_MPI=OFF): "
                     "every rank runs the whole job\n");
#endif
}

void finalize() {
#ifdef PLATEAU_HAVE_MPI
    if (g_active) MPI_Finalize();
    g_active = false;
#endif
}

bool active() { return g_active; }
int rank() { return g_rank; }
int size() { return g_size; }
bool is_root() { return g_rank == 0; }

std::string rank_tag() {
    if (!g_active) return "";
    return " (rank " + std::to_string(g_rank) + " of " + std::to_string(g_size) + ")";
}

void fail(const std::string& where, const std::string& message, int status) {
    std::fprintf(stderr, "%s%s: error: %s\n", where.c_str(), rank_tag().c_str(), one_line(message).c_str());
    std::fflush(stderr);
#ifdef PLATEAU_HAVE_MPI
    if (g_active && g_size > 1) MPI_Abort(MPI_COMM_WORLD, status);
    finalize();
#endif
    std::exit(status);
}

namespace {
#ifdef PLATEAU_HAVE_MPI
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
#endif

template <class T>
std::vector<T> gather(const std::vector<T>& mine) {
#ifdef PLATEAU_HAVE_MPI
    if (g_active && g_size > 1) {
        constexpr int kTag = 7001;
        if (g_rank != 0) {
            send_all(mine, 0, kTag);
            return {};
        }
        std::vector<T> all = mine;
        for (int r = 1; r < g_size; ++r) recv_all(all, r, kTag, all.size());
        return all;
    }
#endif
    return mine;
}
}  // namespace

std::vector<float> gather_floats(const std::vector<float>& mine) { return gather(mine); }
std::vector<double> gather_doubles(const std::vector<double>& mine) { return gather(mine); }
std::vector<std::int64_t> gather_int64s(const std::vector<std::int64_t>& mine) { return gather(mine); }

void send_floats(const std::vector<float>& data, int to, int tag) {
#ifdef PLATEAU_HAVE_MPI
    send_all(data, to, tag);
#else
    (void)data, (void)to, (void)tag;
#endif
}

std::vector<float> recv_floats(int from, int tag) {
    std::vector<float> out;
#ifdef PLATEAU_HAVE_MPI
    recv_all(out, from, tag, 0);
#else
    (void)from, (void)tag;
#endif
    return out;
}

void send_int64s(const std::vector<std::int64_t>& data, int to, int tag) {
#ifdef PLATEAU_HAVE_MPI
    send_all(data, to, tag);
#else
    (void)data, (void)to, (void)tag;
#endif
}

std::vector<std::int64_t> recv_int64s(int from, int tag) {
    std::vector<std::int64_t> out;
#ifdef PLATEAU_HAVE_MPI
    recv_all(out, from, tag, 0);
#else
    (void)from, (void)tag;
#endif
    return out;
}

std::vector<std::int64_t> broadcast(const std::vector<std::int64_t>& from_root) {
    std::vector<std::int64_t> v = from_root;
#ifdef PLATEAU_HAVE_MPI
    if (g_active && g_size > 1) {
        std::int64_t n = std::int64_t(v.size());
        MPI_Bcast(&n, 1, MPI_INT64_T, 0, MPI_COMM_WORLD);
        v.resize(size_t(n));
        for (std::int64_t at = 0; at < n; at += kChunk)
            MPI_Bcast(v.data() + at, int(std::min(kChunk, n - at)), MPI_INT64_T, 0, MPI_COMM_WORLD);
    }
#endif
    return v;
}

double wtime() {
#ifdef PLATEAU_HAVE_MPI
    if (g_active) return MPI_Wtime();
#endif
    return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

}  // namespace plateau::cli::mpi
