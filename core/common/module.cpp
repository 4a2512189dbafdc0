#include "common/module.h"

#include <dlfcn.h>
#include <link.h>

#include <filesystem>
#include <map>
#include <mutex>

#include "common/error.h"

namespace plateau::modules {

namespace {

struct Registry {
    std::mutex mutex;
    std::map<std::string, const void*, std::less<>> tables;
};

Registry& registry() {
    static Registry r;
    return r;
}

}  // namespace

std::string directory() {
    Dl_info info{};
    if (dladdr(reinterpret_cast<const void*>(&directory), &info) == 0 || !info.dli_fname)
        throw Error("cannot locate libplateau_core (dladdr failed), so its modules cannot be found");
    std::error_code ec;
    auto lib = std::filesystem::canonical(info.dli_fname, ec);
    if (ec) lib = info.dli_fname;
    return (lib.parent_path() / "plateau").string();
}

const void* load(const char* name, std::uint32_t abi, std::size_t table_size) {
    auto& r = registry();
    std::lock_guard lock(r.mutex);
    if (auto it = r.tables.find(name); it != r.tables.end()) return it->second;
    const std::string file = directory() + "/plateau_" + name + ".so";
    // RTLD_GLOBAL: Open MPI's own components, which it dlopens at MPI_Init, resolve symbols of
    // libmpi through the global scope. The modules export nothing but their entry point.
    void* handle = dlopen(file.c_str(), RTLD_NOW | RTLD_GLOBAL);
    if (!handle) {
        const char* why = dlerror();
        throw Error(std::string("cannot load the ") + name + " module " + file + ": " + (why ? why : "unknown error"));
    }
    const std::string symbol = std::string("plateau_module_") + name;
    using Entry = const void* (*)(std::uint32_t, std::size_t);
    auto entry = reinterpret_cast<Entry>(dlsym(handle, symbol.c_str()));
    if (!entry) throw Error(file + ": no entry point " + symbol + " (not a Plateau module)");
    const void* t = entry(abi, table_size);
    if (!t) throw Error(file + ": built from other sources than this program (interface version differs); rebuild");
    r.tables.emplace(name, t);
    return t;
}

bool is_loaded(const char* name) {
    auto& r = registry();
    std::lock_guard lock(r.mutex);
    return r.tables.find(name) != r.tables.end();
}

std::vector<std::string> loaded_objects() {
    std::vector<std::string> out;
    dl_iterate_phdr(
        [](dl_phdr_info* info, size_t, void* data) {
            auto& v = *static_cast<std::vector<std::string>*>(data);
            v.emplace_back(info->dlpi_name && info->dlpi_name[0] ? info->dlpi_name : "(executable)");
            return 0;
        },
        &out);
    return out;
}

}  // namespace plateau::modules
