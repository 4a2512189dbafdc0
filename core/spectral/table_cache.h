// Plateau — the expensive tables behind some schemes (lut, fourier-table, the adaptive
// calibration, the Gaussian fits of fourier), built once per process.
//
// A table is identified by a key that names every parameter it depends on. The first request
// builds it; every later request in the process — the scheme a scene builds to validate its
// settings, the one it renders with, the schemes of a study — gets the same table, which lives
// until the process ends. A build that takes longer than a second says on stderr what it builds
// and, when done, how long it took. With PLATEAU_CACHE_DIR set, tables that have an on-disk form
// are also kept there, under their key and the build ID of the library that made them, so a
// table is read back only when every parameter and the program are the same.
#pragma once

#include <cstdint>
#include <cstring>
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <typeinfo>
#include <vector>

namespace plateau::spectral {

/// The on-disk form of a table (optional): `save` gives its bytes, `load` rebuilds the table from
/// them and returns null when they do not make one.
template <class T>
struct TableCodec {
    std::function<std::vector<char>(const T&)> save;
    std::function<std::shared_ptr<const T>(std::span<const char>)> load;
};

namespace detail {
std::shared_ptr<const void> cached_table(const std::type_info& type, const std::string& key, const std::string& what,
                                         const std::function<std::shared_ptr<const void>()>& build,
                                         const std::function<std::vector<char>(const void*)>& save,
                                         const std::function<std::shared_ptr<const void>(std::span<const char>)>& load);
}  // namespace detail

/// The table of type T for `key`: from this process's memory, else from the disk cache, else
/// built (and then stored in both). `what` names it in the progress line ("the lut table
/// (du 4 nm, 65 angles, ...)"). Safe to call from several threads; a table is built once.
template <class T>
std::shared_ptr<const T> cached_table(const std::string& key, const std::string& what,
                                      const std::function<std::shared_ptr<const T>()>& build,
                                      const TableCodec<T>& codec = {}) {
    std::function<std::vector<char>(const void*)> save;
    std::function<std::shared_ptr<const void>(std::span<const char>)> load;
    if (codec.save && codec.load) {
        save = [&codec](const void* t) { return codec.save(*static_cast<const T*>(t)); };
        load = [&codec](std::span<const char> bytes) -> std::shared_ptr<const void> { return codec.load(bytes); };
    }
    return std::static_pointer_cast<const T>(detail::cached_table(
        typeid(T), key, what, [&build]() -> std::shared_ptr<const void> { return build(); }, save, load));
}

/// What the cache did in this process (tests, reports).
struct TableCacheStats {
    int built = 0;             ///< tables computed
    int read_from_disk = 0;    ///< tables read from PLATEAU_CACHE_DIR
    int written_to_disk = 0;   ///< tables stored in PLATEAU_CACHE_DIR
    int reused = 0;            ///< requests answered from memory
};
TableCacheStats table_cache_stats();

/// Forgets every table held in memory (tests of the disk cache); schemes keep theirs.
void table_cache_forget_memory();

/// Helpers for codecs: plain values and vectors of trivially copyable values as bytes.
class TableWriter {
public:
    template <class V>
    void value(const V& v) {
        const char* p = reinterpret_cast<const char*>(&v);
        m_bytes.insert(m_bytes.end(), p, p + sizeof(V));
    }
    template <class V>
    void vector(const std::vector<V>& v) {
        value(static_cast<std::uint64_t>(v.size()));
        const char* p = reinterpret_cast<const char*>(v.data());
        m_bytes.insert(m_bytes.end(), p, p + v.size() * sizeof(V));
    }
    std::vector<char> bytes() && { return std::move(m_bytes); }

private:
    std::vector<char> m_bytes;
};

/// Reads what TableWriter wrote; ok() turns false (and stays false) on any short read.
class TableReader {
public:
    explicit TableReader(std::span<const char> bytes) : m_bytes(bytes) {}
    template <class V>
    V value() {
        V v{};
        if (m_pos + sizeof(V) > m_bytes.size()) return m_ok = false, v;
        std::memcpy(&v, m_bytes.data() + m_pos, sizeof(V));
        m_pos += sizeof(V);
        return v;
    }
    template <class V>
    std::vector<V> vector() {
        const auto n = value<std::uint64_t>();
        if (!m_ok || n > (m_bytes.size() - m_pos) / sizeof(V)) return m_ok = false, std::vector<V>{};
        std::vector<V> v(n);
        std::memcpy(v.data(), m_bytes.data() + m_pos, n * sizeof(V));
        m_pos += n * sizeof(V);
        return v;
    }
    /// True when everything was read and nothing is left over.
    bool ok() const { return m_ok && m_pos == m_bytes.size(); }

private:
    std::span<const char> m_bytes;
    size_t m_pos = 0;
    bool m_ok = true;
};

}  // namespace plateau::spectral
