#include "io/atomic_file.h"

#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>

#include "common/error.h"
#include "common/limits.h"

namespace plateau::io {

namespace fs = std::filesystem;

namespace {

// --- Temporary files being written, for the signal handler (async-signal-safe: fixed slots,
// lock-free atomics, unlink only). ---------------------------------------------------------
struct Slot {
    std::atomic<int> state{0};  // 0 free, 1 being filled, 2 holds a path to remove on a signal
    char path[4096];
};
constexpr int kSlots = 128;
Slot g_slots[kSlots];
static_assert(std::atomic<int>::is_always_lock_free);

int register_temporary(const std::string& path) {
    if (path.size() >= sizeof(Slot::path)) return -1;
    for (int i = 0; i < kSlots; ++i) {
        int expected = 0;
        if (g_slots[i].state.compare_exchange_strong(expected, 1)) {
            std::memcpy(g_slots[i].path, path.c_str(), path.size() + 1);
            g_slots[i].state.store(2);
            return i;
        }
    }
    return -1;  // more than kSlots files at once: this one is still removed on errors
}

void release_slot(int slot) {
    if (slot >= 0) g_slots[slot].state.store(0);
}

extern "C" void remove_temporaries_and_reraise(int sig) {
    for (auto& s : g_slots)
        if (s.state.load() == 2) ::unlink(s.path);
    // SA_RESETHAND restored the default action: the signal, delivered again when the handler
    // returns, ends the process with the status a shell expects (130 for SIGINT, ...).
    ::raise(sig);
}

// --- Stale temporary files -----------------------------------------------------------------
std::mutex g_stale_mutex;
// Per directory (scanned once per process): temporary files of processes that are gone.
std::map<std::string, std::vector<std::string>> g_stale;

bool all_digits(std::string_view s) {
    return !s.empty() && std::all_of(s.begin(), s.end(), [](unsigned char c) { return std::isdigit(c); });
}

/// ".STEM.tmp-PID-N.EXT" → PID (0 when the name is not of that form). Stem and extension are
/// not known here: the pid is the last ".tmp-<digits>-<digits>" before the extension.
long temporary_pid(const std::string& name, std::string* target_name) {
    if (name.size() < 8 || name[0] != '.') return 0;
    for (size_t at = name.rfind(".tmp-"); at != std::string::npos && at > 0; at = name.rfind(".tmp-", at - 1)) {
        const size_t dash = name.find('-', at + 5);
        if (dash == std::string::npos) continue;
        size_t end = dash + 1;
        while (end < name.size() && std::isdigit(static_cast<unsigned char>(name[end]))) ++end;
        const std::string_view pid(name.data() + at + 5, dash - at - 5), n(name.data() + dash + 1, end - dash - 1);
        const std::string ext = name.substr(end);
        if (!all_digits(pid) || !all_digits(n) || (!ext.empty() && ext.find('.', 1) != std::string::npos) ||
            (!ext.empty() && ext[0] != '.'))
            continue;
        if (target_name) *target_name = name.substr(1, at - 1) + ext;
        return std::strtol(std::string(pid).c_str(), nullptr, 10);
    }
    return 0;
}

bool process_alive(long pid) { return pid == ::getpid() || ::kill(static_cast<pid_t>(pid), 0) == 0 || errno != ESRCH; }

}  // namespace

std::string temporary_path_for(const std::string& target) {
    static std::atomic<unsigned> counter{0};
    const fs::path p(target);
    const std::string stem = p.stem().string(), ext = p.extension().string();
    const std::string name =
        "." + stem + ".tmp-" + std::to_string(::getpid()) + "-" + std::to_string(counter.fetch_add(1)) + ext;
    return (p.parent_path() / name).string();
}

int remove_stale_temporaries(const std::string& target) {
    const fs::path t(target);
    const std::string dir = t.parent_path().string(), want = t.filename().string();
    std::lock_guard lock(g_stale_mutex);
    auto it = g_stale.find(dir);
    if (it == g_stale.end()) {
        std::vector<std::string> found;
        std::error_code ec;
        for (fs::directory_iterator d(dir.empty() ? "." : dir, ec), end; !ec && d != end; d.increment(ec)) {
            const std::string name = d->path().filename().string();
            if (const long pid = temporary_pid(name, nullptr); pid > 0 && !process_alive(pid)) found.push_back(name);
        }
        it = g_stale.emplace(dir, std::move(found)).first;
    }
    int removed = 0;
    auto& names = it->second;
    for (auto n = names.begin(); n != names.end();) {
        std::string of;
        temporary_pid(*n, &of);
        if (of == want) {
            std::error_code ec;
            if (fs::remove(t.parent_path() / *n, ec)) ++removed;
            n = names.erase(n);
        } else {
            ++n;
        }
    }
    return removed;
}

void install_signal_cleanup() {
    for (int sig : {SIGINT, SIGTERM, SIGHUP}) {
        struct sigaction old {};
        if (::sigaction(sig, nullptr, &old) == 0 && old.sa_handler == SIG_IGN) continue;
        struct sigaction sa {};
        sa.sa_handler = remove_temporaries_and_reraise;
        sigemptyset(&sa.sa_mask);
        sa.sa_flags = SA_RESETHAND;
        ::sigaction(sig, &sa, nullptr);
    }
}

void commit_file(const std::string& temporary, const std::string& target) {
    std::error_code ec;
    fs::rename(temporary, target, ec);
    if (ec) {
        fs::remove(temporary, ec);
        throw Error(target + ": cannot move the finished file into place: " + ec.message());
    }
}

namespace {
std::string shown_path(const std::string& path) {
    return path.size() > 80 ? path.substr(0, 60) + "..." + path.substr(path.size() - 17) : path;
}
}  // namespace

void check_output_name(const std::string& path, std::string_view what, const std::vector<std::string>& extensions) {
    if (path.empty()) throw Error(std::string(what) + ": empty file name");
    const fs::path p(path);
    const std::string shown = shown_path(path);
    const std::string name = p.filename().string();
    if (name.size() > limits::kMaxFileNameBytes)
        throw Error(std::string(what) + ": '" + shown + "': the file name has " + std::to_string(name.size()) +
                    " bytes; at most " + std::to_string(limits::kMaxFileNameBytes) + " are accepted");
    for (const auto& part : p.parent_path())
        if (part.string().size() > 255)
            throw Error(std::string(what) + ": '" + shown + "': a directory name is longer than 255 bytes");
    if (path.size() >= 4000) throw Error(std::string(what) + ": '" + shown + "': the path is longer than 4000 bytes");
    if (!extensions.empty()) {
        std::string ext = p.extension().string();
        std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
        if (std::find(extensions.begin(), extensions.end(), ext) == extensions.end()) {
            std::string list;
            for (const auto& e : extensions) list += (list.empty() ? "" : " or ") + e;
            throw Error(std::string(what) + ": '" + shown + "': expected a file name ending in " + list +
                        (ext.empty() ? std::string(" (it has no extension)") : " (not " + ext + ")"));
        }
    }
}

void check_writable_destination(const std::string& path, std::string_view what,
                                const std::vector<std::string>& extensions) {
    check_output_name(path, what, extensions);
    const fs::path p(path);
    const std::string shown = shown_path(path);
    std::error_code ec;
    const fs::path parent = p.parent_path();
    if (!parent.empty() && !fs::is_directory(parent, ec))
        throw Error(std::string(what) + ": '" + shown + "': directory '" + parent.string() + "' does not exist");
    if (fs::is_directory(p, ec)) throw Error(std::string(what) + ": '" + shown + "' is a directory");
}

void write_text_file(const std::string& path, std::string_view content) {
    TemporaryFile tmp(path);
    {
        std::ofstream out(tmp.path(), std::ios::binary);
        if (!out) throw Error(path + ": cannot create file: " + std::strerror(errno));
        out.write(content.data(), static_cast<std::streamsize>(content.size()));
        out.flush();
        if (!out) throw Error(path + ": write failed: " + std::strerror(errno));
        out.close();
        if (!out) throw Error(path + ": write failed: " + std::strerror(errno));
    }
    tmp.commit();
}

namespace {
std::mutex g_group_mutex;
OutputGroup* g_group = nullptr;  // the innermost open group
}  // namespace

TemporaryFile::TemporaryFile(const std::string& target) : m_target(target), m_temp(temporary_path_for(target)) {
    remove_stale_temporaries(target);
    m_slot = register_temporary(m_temp);
}

TemporaryFile::~TemporaryFile() {
    if (!m_done) {
        std::error_code ec;
        fs::remove(m_temp, ec);
        release_slot(m_slot);
    }
}

void TemporaryFile::commit() {
    {
        std::lock_guard lock(g_group_mutex);
        if (g_group) {
            g_group->m_entries.push_back({m_temp, m_target, m_slot});
            m_done = true;
            return;
        }
    }
    try {
        commit_file(m_temp, m_target);
    } catch (...) {
        release_slot(m_slot);
        m_done = true;
        throw;
    }
    release_slot(m_slot);
    m_done = true;
}

OutputGroup::OutputGroup() {
    std::lock_guard lock(g_group_mutex);
    m_outer = g_group;
    g_group = this;
}

OutputGroup::~OutputGroup() {
    {
        std::lock_guard lock(g_group_mutex);
        if (g_group == this) g_group = m_outer;
    }
    if (m_done) return;
    for (const auto& e : m_entries) {
        std::error_code ec;
        fs::remove(e.temporary, ec);
        release_slot(e.slot);
    }
}

void OutputGroup::commit() {
    {
        std::lock_guard lock(g_group_mutex);
        if (g_group == this) g_group = m_outer;
    }
    // Inside an outer group the files join it and move with it.
    if (m_outer) {
        std::lock_guard lock(g_group_mutex);
        m_outer->m_entries.insert(m_outer->m_entries.end(), m_entries.begin(), m_entries.end());
        m_done = true;
        return;
    }
    m_done = true;
    for (size_t i = 0; i < m_entries.size(); ++i) {
        std::error_code ec;
        fs::rename(m_entries[i].temporary, m_entries[i].target, ec);
        if (!ec) {
            release_slot(m_entries[i].slot);
            continue;
        }
        std::error_code ignore;
        for (size_t j = 0; j < i; ++j) fs::remove(m_entries[j].target, ignore);
        for (size_t j = i; j < m_entries.size(); ++j) {
            fs::remove(m_entries[j].temporary, ignore);
            release_slot(m_entries[j].slot);
        }
        throw Error(m_entries[i].target + ": cannot move the finished file into place: " + ec.message());
    }
}

}  // namespace plateau::io
