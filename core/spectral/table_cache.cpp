#include "spectral/table_cache.h"

#include <dlfcn.h>
#include <elf.h>
#include <link.h>

#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <optional>
#include <thread>
#include <typeindex>

#include "io/atomic_file.h"

namespace plateau::spectral {

namespace {

namespace fs = std::filesystem;

struct Entry {
    std::once_flag once;
    std::shared_ptr<const void> table;
};

struct Cache {
    std::mutex mutex;
    std::map<std::pair<std::type_index, std::string>, std::shared_ptr<Entry>> entries;
    TableCacheStats stats;
};

// Never destroyed: the tables live until the process ends, and freeing them at exit would only
// cost time.
Cache& cache() {
    static Cache* c = new Cache;
    return *c;
}

/// Says on stderr what is being built when the build takes longer than a second.
class BuildAnnouncer {
public:
    explicit BuildAnnouncer(std::string what) : m_what(std::move(what)), m_start(std::chrono::steady_clock::now()) {
        m_thread = std::thread([this] {
            std::unique_lock lock(m_mutex);
            if (!m_cv.wait_for(lock, std::chrono::seconds(1), [this] { return m_done; })) {
                std::fprintf(stderr, "plateau: building %s ...\n", m_what.c_str());
                std::fflush(stderr);
                m_announced = true;
            }
        });
    }
    ~BuildAnnouncer() {
        {
            std::lock_guard lock(m_mutex);
            m_done = true;
        }
        m_cv.notify_all();
        m_thread.join();
        if (m_announced)
            std::fprintf(stderr, "plateau: built %s in %.1f s\n", m_what.c_str(),
                         std::chrono::duration<double>(std::chrono::steady_clock::now() - m_start).count());
    }
    BuildAnnouncer(const BuildAnnouncer&) = delete;
    BuildAnnouncer& operator=(const BuildAnnouncer&) = delete;

private:
    std::string m_what;
    std::chrono::steady_clock::time_point m_start;
    std::mutex m_mutex;
    std::condition_variable m_cv;
    bool m_done = false, m_announced = false;
    std::thread m_thread;
};

/// The GNU build ID of the object holding this code (libplateau_core.so), hex; "" if none.
std::string build_id() {
    struct Search {
        ElfW(Addr) code;
        std::string id;
    } search{reinterpret_cast<ElfW(Addr)>(&build_id), {}};
    dl_iterate_phdr(
        [](dl_phdr_info* info, size_t, void* data) {
            auto& s = *static_cast<Search*>(data);
            bool mine = false;
            for (int i = 0; i < info->dlpi_phnum; ++i) {
                const auto& ph = info->dlpi_phdr[i];
                const ElfW(Addr) lo = info->dlpi_addr + ph.p_vaddr;
                if (ph.p_type == PT_LOAD && s.code >= lo && s.code < lo + ph.p_memsz) mine = true;
            }
            if (!mine) return 0;
            for (int i = 0; i < info->dlpi_phnum; ++i) {
                const auto& ph = info->dlpi_phdr[i];
                if (ph.p_type != PT_NOTE) continue;
                const char* p = reinterpret_cast<const char*>(info->dlpi_addr + ph.p_vaddr);
                const char* end = p + ph.p_memsz;
                while (p + sizeof(ElfW(Nhdr)) <= end) {
                    const auto* n = reinterpret_cast<const ElfW(Nhdr)*>(p);
                    const char* name = p + sizeof(ElfW(Nhdr));
                    const char* desc = name + ((n->n_namesz + 3) & ~3u);
                    if (n->n_type == NT_GNU_BUILD_ID && n->n_namesz == 4 && std::memcmp(name, "GNU", 4) == 0) {
                        static const char* hex = "0123456789abcdef";
                        for (unsigned k = 0; k < n->n_descsz; ++k) {
                            const auto b = static_cast<unsigned char>(desc[k]);
                            s.id += hex[b >> 4];
                            s.id += hex[b & 15];
                        }
                        return 1;
                    }
                    p = desc + ((n->n_descsz + 3) & ~3u);
                }
            }
            return 1;
        },
        &search);
    return search.id;
}

std::uint64_t fnv1a(std::string_view s) {
    std::uint64_t h = 1469598103934665603ull;
    for (unsigned char c : s) h = (h ^ c) * 1099511628211ull;
    return h;
}

constexpr std::string_view kMagic = "PLATEAU-TABLE 1\n";

std::string disk_directory() {
    const char* d = std::getenv("PLATEAU_CACHE_DIR");
    return d && *d ? d : "";
}

fs::path disk_file(const std::string& dir, const std::string& full_key) {
    char name[32];
    std::snprintf(name, sizeof name, "%016llx.table", static_cast<unsigned long long>(fnv1a(full_key)));
    return fs::path(dir) / name;
}

/// The payload stored under exactly `full_key`, or nothing.
std::optional<std::vector<char>> read_disk(const fs::path& file, const std::string& full_key) {
    std::ifstream in(file, std::ios::binary);
    if (!in) return std::nullopt;
    std::vector<char> all((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    TableReader r(all);
    std::string magic(kMagic.size(), '\0');
    for (char& c : magic) c = r.value<char>();
    const auto key = r.vector<char>();
    const auto payload = r.vector<char>();
    const auto sum = r.value<std::uint64_t>();
    if (!r.ok() || magic != kMagic || std::string(key.begin(), key.end()) != full_key ||
        sum != fnv1a(std::string_view(payload.data(), payload.size())))
        return std::nullopt;
    return payload;
}

void write_disk(const fs::path& file, const std::string& full_key, const std::vector<char>& payload) {
    TableWriter w;
    for (char c : kMagic) w.value(c);
    w.vector(std::vector<char>(full_key.begin(), full_key.end()));
    w.vector(payload);
    w.value(fnv1a(std::string_view(payload.data(), payload.size())));
    const std::vector<char> bytes = std::move(w).bytes();
    fs::create_directories(file.parent_path());
    io::write_text_file(file.string(), std::string_view(bytes.data(), bytes.size()));
}

}  // namespace

namespace detail {

std::shared_ptr<const void> cached_table(const std::type_info& type, const std::string& key, const std::string& what,
                                         const std::function<std::shared_ptr<const void>()>& build,
                                         const std::function<std::vector<char>(const void*)>& save,
                                         const std::function<std::shared_ptr<const void>(std::span<const char>)>& load) {
    auto& c = cache();
    std::shared_ptr<Entry> entry;
    {
        std::lock_guard lock(c.mutex);
        auto& e = c.entries[{std::type_index(type), key}];
        if (!e) e = std::make_shared<Entry>();
        entry = e;
    }
    bool computed = false;
    // Only the first caller of a key builds; the others wait for it (other keys build meanwhile).
    std::call_once(entry->once, [&] {
        computed = true;
        const std::string dir = save && load ? disk_directory() : "";
        const std::string id = dir.empty() ? "" : build_id();
        const std::string full_key = std::string(type.name()) + "\n" + id + "\n" + key;
        const fs::path file = id.empty() ? fs::path() : disk_file(dir, full_key);
        if (!file.empty())
            if (const auto bytes = read_disk(file, full_key))
                if (auto t = load(*bytes)) {
                    entry->table = std::move(t);
                    std::lock_guard lock(c.mutex);
                    ++c.stats.read_from_disk;
                    return;
                }
        {
            BuildAnnouncer announce(what);
            entry->table = build();
        }
        {
            std::lock_guard lock(c.mutex);
            ++c.stats.built;
        }
        if (!file.empty()) {
            try {
                write_disk(file, full_key, save(entry->table.get()));
                std::lock_guard lock(c.mutex);
                ++c.stats.written_to_disk;
            } catch (const std::exception& e) {
                std::fprintf(stderr, "plateau: warning: table cache %s: %s\n", dir.c_str(), e.what());
            }
        }
    });
    if (!computed) {
        std::lock_guard lock(c.mutex);
        ++c.stats.reused;
    }
    return entry->table;
}

}  // namespace detail

TableCacheStats table_cache_stats() {
    auto& c = cache();
    std::lock_guard lock(c.mutex);
    return c.stats;
}

void table_cache_forget_memory() {
    auto& c = cache();
    std::lock_guard lock(c.mutex);
    c.entries.clear();
}

}  // namespace plateau::spectral
