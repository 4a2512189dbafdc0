// Running Surface Evolver as a child process: posix_spawn (own process group, stdin /dev/null,
// stdout and stderr into one pipe), poll with a deadline, a private temporary directory for the
// command file and the dump.
#include "geometry/evolver_run.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <sstream>

#include "common/error.h"

extern char** environ;

namespace plateau::geometry {

namespace fs = std::filesystem;

const char* const kDefaultEvolverCommands = "g 10; r; u; V; g 20; r; u; V; g 40; u; V; g 40";

namespace {

/// The marker of the lines Plateau asks Evolver to print.
constexpr const char* kMark = "@@plateau ";

class TempDir {
public:
    TempDir() {
        const char* base = std::getenv("TMPDIR");
        std::string tmpl = std::string(base && *base ? base : "/tmp") + "/plateau-evolver-XXXXXX";
        if (!::mkdtemp(tmpl.data()))
            throw Error(std::string("cannot create a temporary directory for Evolver: ") + std::strerror(errno));
        m_path = tmpl;
    }
    ~TempDir() {
        std::error_code ec;
        fs::remove_all(m_path, ec);
    }
    const std::string& path() const { return m_path; }

private:
    std::string m_path;
};

struct Fd {
    int fd = -1;
    ~Fd() {
        if (fd >= 0) ::close(fd);
    }
};

std::string one_line(const std::vector<std::string>& lines) {
    std::string s;
    for (const auto& l : lines) {
        if (!s.empty()) s += " | ";
        s += l;
    }
    if (s.size() > 600) s = "..." + s.substr(s.size() - 600);
    return s;
}

std::string clean(std::string l) {
    while (!l.empty() && (l.back() == '\r' || l.back() == ' ' || l.back() == '\t')) l.pop_back();
    // Evolver prints its prompt without a newline; the echoed command follows it.
    for (const char* prompt : {"Enter command: ", "more> "})
        while (l.rfind(prompt, 0) == 0) l.erase(0, std::strlen(prompt));
    std::string out;
    for (char c : l) out += (static_cast<unsigned char>(c) >= 32 || c == '\t') ? c : '?';
    return out;
}

void parse_reported(const std::string& l, EvolverReported& r) {
    std::istringstream in(l.substr(std::strlen(kMark)));
    std::string key;
    in >> key;
    if (key == "total_area") in >> r.total_area;
    if (key == "total_energy") in >> r.total_energy;
    if (key == "scale") in >> r.scale;
    if (key == "counts") in >> r.vertices >> r.edges >> r.facets >> r.bodies;
    if (key == "body") {
        EvolverReported::Body b;
        if (in >> b.id >> b.volume >> b.target >> b.pressure) r.body.push_back(b);
    }
}

}  // namespace

std::string evolver_program(const EvolverRunOptions& o) {
    if (!o.evolver.empty()) return o.evolver;
    if (const char* e = std::getenv("PLATEAU_EVOLVER"); e && *e) return e;
    return "evolver-nox-d";
}

EvolverRunResult run_evolver(const std::string& datafile, const EvolverRunOptions& o) {
    EvolverRunResult res;
    res.program = evolver_program(o);
    res.commands = o.commands.empty() ? kDefaultEvolverCommands : o.commands;
    const std::string what = "evolver: " + datafile;
    {
        std::error_code ec;
        if (!fs::is_regular_file(datafile, ec)) throw Error(what + ": no such datafile");
    }
    if (!(o.timeout_s > 0)) throw Error(what + ": the timeout must be positive");
    TempDir dir;
    const std::string dump = dir.path() + "/evolved.dmp", cmd = dir.path() + "/commands.cmd";
    {
        std::ofstream out(cmd);
        out << res.commands << "\n";
        out << "dump \"" << dump << "\"\n";
        out << "printf \"" << kMark << "total_area %.17g\\n\", total_area\n";
        out << "printf \"" << kMark << "total_energy %.17g\\n\", total_energy\n";
        out << "printf \"" << kMark << "scale %.17g\\n\", scale\n";
        out << "printf \"" << kMark << "counts %d %d %d %d\\n\", vertex_count, edge_count, facet_count, body_count\n";
        out << "foreach body bb do printf \"" << kMark
            << "body %d %.17g %.17g %.17g\\n\", bb.id, bb.volume, bb.target, bb.pressure\n";
        out << "q\n";
        if (!out) throw Error(what + ": cannot write the command file in " + dir.path());
    }
    const fs::path data = fs::absolute(datafile);

    int pipefd[2];
    if (::pipe2(pipefd, O_CLOEXEC) != 0) throw Error(what + ": pipe() failed: " + std::strerror(errno));
    Fd rd{pipefd[0]}, wr{pipefd[1]};
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_addopen(&fa, 0, "/dev/null", O_RDONLY, 0);
    posix_spawn_file_actions_adddup2(&fa, wr.fd, 1);
    posix_spawn_file_actions_adddup2(&fa, wr.fd, 2);
    posix_spawn_file_actions_addchdir_np(&fa, data.parent_path().c_str());
    posix_spawnattr_t attr;
    posix_spawnattr_init(&attr);
    posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETPGROUP | POSIX_SPAWN_SETSIGMASK | POSIX_SPAWN_SETSIGDEF);
    posix_spawnattr_setpgroup(&attr, 0);
    sigset_t none, def;
    sigemptyset(&none);
    sigemptyset(&def);
    sigaddset(&def, SIGPIPE);
    sigaddset(&def, SIGINT);
    posix_spawnattr_setsigmask(&attr, &none);
    posix_spawnattr_setsigdefault(&attr, &def);
    const std::string name = data.filename().string();
    std::vector<std::string> args = {res.program, "-x", "-f", cmd, name};
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    pid_t pid = -1;
    const auto t0 = std::chrono::steady_clock::now();
    const int rc = posix_spawnp(&pid, res.program.c_str(), &fa, &attr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&fa);
    posix_spawnattr_destroy(&attr);
    ::close(wr.fd);
    wr.fd = -1;
    if (rc != 0)
        throw Error(what + ": cannot run Evolver '" + res.program + "': " + std::strerror(rc) +
                    " (install Surface Evolver, e.g. Debian's evolver-nox, or give its path with --evolver or "
                    "PLATEAU_EVOLVER)");

    // Read its output until it closes the pipe or the deadline passes.
    std::deque<std::string> tail;
    std::string partial;
    EvolverReported reported;
    auto take = [&](std::string l) {
        l = clean(std::move(l));
        // Messages about the command file name the commands, not the temporary file.
        for (size_t k; (k = l.find(cmd)) != std::string::npos;) l.replace(k, cmd.size(), "(commands)");
        if (l.rfind(kMark, 0) == 0) {
            parse_reported(l, reported);
            return;
        }
        if (l.find(kMark) != std::string::npos) return;  // the echo of Plateau's own commands
        if (o.on_line) o.on_line(l);
        if (l.empty() || l.rfind("Surface Evolver Version", 0) == 0 || l.rfind("Compiled for ", 0) == 0 ||
            l.rfind("Built with ", 0) == 0)
            return;
        tail.push_back(l);
        if (tail.size() > 4) tail.pop_front();
    };
    bool timed_out = false;
    char buf[65536];
    for (;;) {
        const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        if (elapsed > o.timeout_s) {
            timed_out = true;
            break;
        }
        pollfd p{rd.fd, POLLIN, 0};
        const int wait_ms = static_cast<int>(std::min(1000.0, (o.timeout_s - elapsed) * 1000 + 1));
        const int n = ::poll(&p, 1, wait_ms);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) continue;
        const ssize_t got = ::read(rd.fd, buf, sizeof buf);
        if (got < 0 && errno == EINTR) continue;
        if (got <= 0) break;
        partial.append(buf, static_cast<size_t>(got));
        size_t nl;
        while ((nl = partial.find('\n')) != std::string::npos) {
            take(partial.substr(0, nl));
            partial.erase(0, nl + 1);
        }
    }
    if (timed_out) ::kill(-pid, SIGKILL);
    int status = 0;
    while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
    }
    if (!timed_out) ::kill(-pid, SIGKILL);  // anything it left running in its group
    if (!partial.empty()) take(partial);
    res.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    res.last_lines.assign(tail.begin(), tail.end());
    const std::string quoted =
        res.last_lines.empty() ? "(it printed nothing)" : "Evolver's last lines: " + one_line(res.last_lines);
    if (timed_out) {
        char t[32];
        std::snprintf(t, sizeof t, "%g", o.timeout_s);
        throw Error(what + ": Evolver did not finish within the timeout of " + t + " s and was stopped; " + quoted);
    }
    if (WIFSIGNALED(status))
        throw Error(what + ": Evolver was killed by signal " + std::to_string(WTERMSIG(status)) + "; " + quoted);
    if (WIFEXITED(status) && WEXITSTATUS(status) != 0)
        throw Error(what + ": Evolver exited with status " + std::to_string(WEXITSTATUS(status)) +
                    " (a datafile or command error); " + quoted);
    std::ifstream in(dump, std::ios::binary);
    std::ostringstream ss;
    if (in) ss << in.rdbuf();
    res.dump_text = ss.str();
    if (res.dump_text.empty())
        throw Error(what + ": Evolver finished without writing the dump (did the commands end Evolver early?); " +
                    quoted);
    res.reported = std::move(reported);
    return res;
}

EvolvedSurface evolve_datafile(const std::string& datafile, const EvolverRunOptions& o) {
    static std::mutex mutex;
    static std::map<std::string, std::shared_ptr<const EvolverRunResult>> cache;
    std::error_code ec;
    const auto size = fs::file_size(datafile, ec);
    const auto mtime = fs::last_write_time(datafile, ec).time_since_epoch().count();
    const std::string key = evolver_program(o) + '\n' + fs::absolute(datafile).string() + '\n' + std::to_string(size) +
                            '\n' + std::to_string(mtime) + '\n' +
                            (o.commands.empty() ? kDefaultEvolverCommands : o.commands);
    std::shared_ptr<const EvolverRunResult> run;
    {
        std::lock_guard<std::mutex> lock(mutex);
        if (auto it = cache.find(key); it != cache.end()) run = it->second;
    }
    if (!run) {
        run = std::make_shared<const EvolverRunResult>(run_evolver(datafile, o));
        std::lock_guard<std::mutex> lock(mutex);
        cache.emplace(key, run);
    }
    EvolvedSurface out{parse_evolver_file(run->dump_text, datafile + ": evolved dump"), *run};
    EvolverFacts& f = out.surface.facts;
    const EvolverReported& r = run->reported;
    f.total_area = r.total_area;
    if (std::isfinite(r.total_energy)) f.energy = r.total_energy;
    if (std::isfinite(r.scale)) f.scale = r.scale;
    for (auto& b : f.bodies)
        for (const auto& rb : r.body)
            if (rb.id == b.id) {
                b.volume = rb.volume;
                if (!b.pressure_prescribed) b.pressure = rb.pressure;
            }
    return out;
}

std::unique_ptr<MeshCluster> load_evolved_cluster(const std::string& datafile, const EvolverRunOptions& o,
                                                  const Placement& placement, const MeshBuildOptions& build) {
    EvolvedSurface e = evolve_datafile(datafile, o);
    return build_evolver_cluster(std::move(e.surface), fs::path(datafile).filename().string(), placement, build);
}

}  // namespace plateau::geometry
