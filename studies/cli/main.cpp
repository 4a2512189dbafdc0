// plateau — the command-line front end of Plateau. Every subcommand is registered from its
// own folder under studies/ (see cli/command.h).
#include <cstdio>
#include <exception>
#include <string>

#include "cli/commands.h"
#include "cli/mpi_session.h"
#include "common/error.h"
#include "common/version.h"

int main(int argc, char** argv) {
    using namespace plateau;
    cli::mpi::init(&argc, &argv);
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
        std::fprintf(stderr, "%s: error: %s\n", where.c_str(), e.what());
        if (app.get_subcommands().empty()) std::fprintf(stderr, "Run 'plateau --help' for the list of subcommands.\n");
        return cli::kExitUsage;
    } catch (const Error& e) {
        // Raised by an option callback.
        std::fprintf(stderr, "plateau: error: %s\n", e.what());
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
    } catch (const std::exception& e) {
        cli::mpi::fail(where, std::string("internal error: ") + e.what(), 1);
    }
}
