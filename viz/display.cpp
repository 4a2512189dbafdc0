#include "display.h"

#include <X11/Xlib.h>
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <mutex>
#include <string>

#include "common/error.h"

namespace plateau::viz {

namespace {

pid_t g_xvfb = -1;
// One connection to our Xvfb for the life of the process (see start_xvfb).
Display* g_keep = nullptr;

void stop_xvfb() {
    if (g_keep) {
        XCloseDisplay(g_keep);
        g_keep = nullptr;
    }
    if (g_xvfb > 0) {
        ::kill(g_xvfb, SIGTERM);
        int status = 0;
        ::waitpid(g_xvfb, &status, 0);
        g_xvfb = -1;
    }
}

bool can_connect(const char* display) {
    Display* d = XOpenDisplay(display);
    if (!d) return false;
    XCloseDisplay(d);
    return true;
}

void start_xvfb() {
    int fds[2];
    if (::pipe(fds) != 0) throw Error("cannot start Xvfb: pipe() failed");
    const pid_t pid = ::fork();
    if (pid < 0) throw Error("cannot start Xvfb: fork() failed");
    if (pid == 0) {
        ::close(fds[0]);
        // Xvfb dies with us even when we are killed (no atexit then): the kernel sends it SIGTERM.
        ::prctl(PR_SET_PDEATHSIG, SIGTERM);
        // Silence Xvfb's own chatter; keep the display-number pipe.
        if (int null = ::open("/dev/null", 0); null >= 0) {
            ::dup2(null, 1);
            ::dup2(null, 2);
        }
        const std::string fd = std::to_string(fds[1]);
        // -noreset: an X server regenerates itself when its last client disconnects, and a
        // connection attempt during that is refused. Other programs connect to the first
        // displays on their own (Open MPI's hwloc probes :0 to :9 for GPUs when mpirun starts):
        // their short visits must not reset the server under VTK.
        ::execlp("Xvfb", "Xvfb", "-displayfd", fd.c_str(), "-screen", "0", "1280x1024x24", "-nolisten", "tcp",
                 "-noreset", static_cast<char*>(nullptr));
        ::_exit(127);
    }
    ::close(fds[1]);
    std::string number;
    pollfd p{fds[0], POLLIN, 0};
    for (int waited = 0; waited < 200; ++waited) {  // up to 20 s
        if (::poll(&p, 1, 100) > 0) {
            char buf[16];
            const ssize_t n = ::read(fds[0], buf, sizeof buf);
            if (n <= 0) break;
            number.append(buf, static_cast<size_t>(n));
            if (number.find('\n') != std::string::npos) break;
        }
        int status = 0;
        if (::waitpid(pid, &status, WNOHANG) == pid) break;  // Xvfb died (or is not installed)
    }
    ::close(fds[0]);
    while (!number.empty() && (number.back() == '\n' || number.back() == ' ')) number.pop_back();
    if (number.empty()) {
        ::kill(pid, SIGTERM);
        ::waitpid(pid, nullptr, 0);
        throw Error(
            "no X display: DISPLAY is unset and Xvfb could not be started. VTK (Debian's build) renders "
            "through X even offscreen: install the 'xvfb' package, or run under 'xvfb-run -a'.");
    }
    g_xvfb = pid;
    std::atexit(stop_xvfb);
    const std::string display = ":" + number;
    ::setenv("DISPLAY", display.c_str(), 1);
    // A client that stays connected: the server is never without one (belt and braces with
    // -noreset), and a server that does not accept connections is an error here, not a crash in
    // VTK, which does not check its own XOpenDisplay.
    g_keep = XOpenDisplay(display.c_str());
    if (!g_keep)
        throw Error("cannot connect to the Xvfb that Plateau started (DISPLAY=" + display +
                    "); run under 'xvfb-run -a' instead");
}

}  // namespace

bool has_user_display() {
    const char* d = std::getenv("DISPLAY");
    return d && *d;
}

void ensure_display() {
    static std::once_flag once;
    std::call_once(once, [] {
        const char* d = std::getenv("DISPLAY");
        if (d && *d) {
            if (can_connect(d)) return;
            throw Error(std::string("cannot connect to the X display DISPLAY=") + d +
                        " (unset DISPLAY to let Plateau start its own Xvfb, or run under 'xvfb-run -a')");
        }
        start_xvfb();
    });
}

}  // namespace plateau::viz
