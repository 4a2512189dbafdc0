// Plateau command line — running under MPI. MPI itself (libmpi and what it loads) is in the
// "mpi" module (cli/mpi_module.cpp), loaded only when an MPI launcher started the process.
#include "cli/mpi_session.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>

#include "common/error.h"
#include "common/module.h"

#ifdef PLATEAU_HAVE_MPI
#include "cli/mpi_module.h"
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

#ifdef PLATEAU_HAVE_MPI
const MpiModule& module() { return modules::table<MpiModule>("mpi"); }
#endif
}  // namespace

void init(int* argc, char*** argv) {
#ifdef PLATEAU_HAVE_MPI
    if (!launched_by_mpirun()) return;
    module().init(argc, argv, &g_rank, &g_size);
    g_active = true;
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
    if (g_active) module().finalize();
#endif
    g_active = false;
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
    if (g_active && g_size > 1) module().abort(status);
#endif
    finalize();
    std::exit(status);
}

std::vector<float> gather_floats(const std::vector<float>& mine) {
#ifdef PLATEAU_HAVE_MPI
    if (g_active && g_size > 1) return module().gather_floats(mine, g_rank, g_size);
#endif
    return mine;
}

std::vector<double> gather_doubles(const std::vector<double>& mine) {
#ifdef PLATEAU_HAVE_MPI
    if (g_active && g_size > 1) return module().gather_doubles(mine, g_rank, g_size);
#endif
    return mine;
}

std::vector<std::int64_t> gather_int64s(const std::vector<std::int64_t>& mine) {
#ifdef PLATEAU_HAVE_MPI
    if (g_active && g_size > 1) return module().gather_int64s(mine, g_rank, g_size);
#endif
    return mine;
}

void send_int64s(const std::vector<std::int64_t>& data, int to, int tag) {
#ifdef PLATEAU_HAVE_MPI
    if (g_active) module().send_int64s(data, to, tag);
#else
    (void)data, (void)to, (void)tag;
#endif
}

std::vector<std::int64_t> recv_int64s(int from, int tag) {
#ifdef PLATEAU_HAVE_MPI
    if (g_active) return module().recv_int64s(from, tag);
#else
    (void)from, (void)tag;
#endif
    return {};
}

void send_floats(const std::vector<float>& data, int to, int tag) {
#ifdef PLATEAU_HAVE_MPI
    if (g_active) module().send_floats(data, to, tag);
#else
    (void)data, (void)to, (void)tag;
#endif
}

std::vector<float> recv_floats(int from, int tag) {
#ifdef PLATEAU_HAVE_MPI
    if (g_active) return module().recv_floats(from, tag);
#else
    (void)from, (void)tag;
#endif
    return {};
}

std::vector<std::int64_t> broadcast(const std::vector<std::int64_t>& from_root) {
#ifdef PLATEAU_HAVE_MPI
    if (g_active && g_size > 1) return module().broadcast(from_root);
#endif
    return from_root;
}

double wtime() {
#ifdef PLATEAU_HAVE_MPI
    if (g_active) return module().wtime();
#endif
    return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

}  // namespace plateau::cli::mpi
