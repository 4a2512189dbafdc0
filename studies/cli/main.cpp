// plateau — the command-line front end of Plateau. Every subcommand is registered from its
// own folder under studies/ (see cli/command.h).
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <filesystem>
#include <new>
#include <string>

#include "cli/commands.h"
#include "cli/mpi_session.h"
#include "common/error.h"
#include "common/module.h"
#include "common/version.h"
#include "io/atomic_file.h"

namespace {
// PLATEAU_REPORT_LIBRARIES=FILE: at exit, FILE lists every shared object the process mapped, one
// a line — what the tests check to show that a command loads only the libraries it uses.
void report_libraries() {
    const char* path = std::getenv("PLATEAU_REPORT_LIBRARIES");
    if (!path || !*path) return;
    if (std::FILE* f = std::fopen(path, "w")) {
        for (const auto& name : plateau::modules::loaded_objects()) std::fprintf(f, "%s\n", name.c_str());
        std::fclose(f);
    }
}

// Commands that fill images of many megabytes. On this kind of machine every fresh 4 KiB page
// costs a trap into the kernel (measured: copying a 25 MB plane takes 50 ms, almost all of it
// page faults), so they run with glibc's malloc asking for transparent huge pages on its large
// blocks (the tunable glibc.malloc.hugetlb=1: madvise(MADV_HUGEPAGE), used when the kernel's THP
// mode is "madvise"). A tunable is read only at start-up, so the process sets it and executes
// itself again, once; PLATEAU_HUGEPAGES=0 turns this off (docs/design.md §8.1).
bool image_command(const char* word) {
    for (const char* c : {"render", "study", "figures", "chart", "thickness"})
        if (std::strcmp(word, c) == 0) return true;
    return false;
}

bool thp_is_madvise() {
    std::FILE* f = std::fopen("/sys/kernel/mm/transparent_hugepage/enabled", "r");
    if (!f) return false;
    char buf[128] = {0};
    const size_t n = std::fread(buf, 1, sizeof buf - 1, f);
    std::fclose(f);
    return n > 0 && std::strstr(buf, "[madvise]") != nullptr;
}

void run_with_huge_pages(int argc, char** argv) {
    if (argc < 2 || !image_command(argv[1])) return;
    const char* off = std::getenv("PLATEAU_HUGEPAGES");
    if (off && std::strcmp(off, "0") == 0) return;
    const char* old = std::getenv("GLIBC_TUNABLES");
    const std::string had = old ? old : "";
    if (had.find("glibc.malloc.hugetlb") != std::string::npos || !thp_is_madvise()) return;
    const std::string tunables = (had.empty() ? "" : had + ":") + "glibc.malloc.hugetlb=1";
    if (::setenv("GLIBC_TUNABLES", tunables.c_str(), 1) != 0) return;
    ::execv("/proc/self/exe", argv);
    // Not executable again (no /proc): carry on with ordinary pages.
    if (old)
        ::setenv("GLIBC_TUNABLES", old, 1);
    else
        ::unsetenv("GLIBC_TUNABLES");
}
}  // namespace

int main(int argc, char** argv) {
    using namespace plateau;
    run_with_huge_pages(argc, argv);
    if (std::getenv("PLATEAU_REPORT_LIBRARIES")) std::atexit(report_libraries);
    cli::mpi::init(&argc, &argv);
    // SIGINT/SIGTERM remove the temporary files of outputs being written, then end the process.
    io::install_signal_cleanup();
    // Under MPI only rank 0 reports; the others keep stderr for their errors.
    if (cli::mpi::active() && !cli::mpi::is_root()) std::freopen("/dev/null", "w", stdout);
    CLI::App app{
        "Plateau: soap-film colour from thin-film interference, and what each spectral sampling "
        "scheme costs in colour error and saves in time.",
        "plateau"};
    app.set_version_flag("--version",
                         std::string("plateau ") + PLATEAU_VERSION_STRING + " (" + PLATEAU_GIT_DESCRIBE + ")");
    app.require_subcommand(1, 1);
    app.fallthrough(false);
    app.footer("Run 'plateau SUBCOMMAND --help' for the options of each subcommand.");

    cli::Action chosen;
    cli::register_film(app, chosen);
    cli::register_color(app, chosen);
    cli::register_chart(app, chosen);
    cli::register_render(app, chosen);
    cli::register_schemes(app, chosen);
    cli::register_study(app, chosen);
    cli::register_study_images(app, chosen);
    cli::register_stress(app, chosen);
    cli::register_design(app, chosen);
    cli::register_cluster(app, chosen);
    cli::register_thickness(app, chosen);
    cli::register_view(app, chosen);
    cli::register_figures(app, chosen);

    // An unknown first word is a mistyped subcommand: say so instead of "a subcommand is required".
    if (argc > 1 && argv[1][0] != '-') {
        bool known = false;
        for (const auto* sub : app.get_subcommands({})) known = known || sub->get_name() == argv[1];
        if (!known) {
            std::fprintf(stderr,
                         "plateau: error: unknown subcommand '%s'\nRun 'plateau --help' for the list of subcommands.\n",
                         argv[1]);
            return cli::kExitUsage;
        }
    }
    try {
        app.parse(argc, argv);
    } catch (const CLI::CallForHelp& e) {
        return app.exit(e);
    } catch (const CLI::CallForAllHelp& e) {
        return app.exit(e);
    } catch (const CLI::CallForVersion& e) {
        return app.exit(e);
    } catch (const CLI::ParseError& e) {
        std::string where = "plateau";
        for (const auto* sub : app.get_subcommands()) where += " " + sub->get_name();
        std::fprintf(stderr, "%s: error: %s\n", where.c_str(), one_line(e.what()).c_str());
        if (app.get_subcommands().empty()) std::fprintf(stderr, "Run 'plateau --help' for the list of subcommands.\n");
        return cli::kExitUsage;
    } catch (const Error& e) {
        // Raised by an option callback.
        std::fprintf(stderr, "plateau: error: %s\n", one_line(e.what()).c_str());
        return cli::kExitUsage;
    }

    std::string where = "plateau";
    for (const auto* sub = app.get_subcommands().empty() ? nullptr : app.get_subcommands().front(); sub;
         sub = sub->get_subcommands().empty() ? nullptr : sub->get_subcommands().front())
        where += " " + sub->get_name();
    if (!chosen) {
        std::fprintf(stderr, "%s: error: a subcommand is required (see '%s --help')\n", where.c_str(), where.c_str());
        return cli::kExitUsage;
    }
    try {
        const int status = chosen();
        cli::mpi::finalize();
        return status;
    } catch (const Error& e) {
        cli::mpi::fail(where, e.what(), cli::kExitUsage);
    } catch (const std::bad_alloc&) {
        cli::mpi::fail(where,
                       "out of memory: the job needs more memory than this machine has available (reduce the image "
                       "size, samples, AOVs or spectral channels)",
                       cli::kExitUsage);
    } catch (const std::filesystem::filesystem_error& e) {
        // The file system refused a name or an operation (name too long, permission denied, ...).
        std::string msg = e.code().message();
        if (!e.path1().empty()) msg = e.path1().string() + ": " + msg;
        cli::mpi::fail(where, msg, cli::kExitUsage);
    } catch (const std::exception& e) {
        cli::mpi::fail(where, std::string("internal error: ") + e.what(), 1);
    }
}
