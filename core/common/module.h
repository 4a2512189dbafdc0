// Plateau — parts of the program that are loaded when first used (modules).
//
// The libraries behind image files and colour management (OpenEXR, libpng, OpenColorIO,
// OpenImageIO), ray tracing (Embree), figures and views (VTK, X11) and MPI cost from 10 ms to
// half a second to load, and most commands need none of them. Each sits in a module,
// `plateau/plateau_<name>.so` in the directory of libplateau_core.so, that exports one table of
// functions. The function the rest of the program calls (io::write_exr, viz::save_figure_png,
// the RayTracer, cli::mpi::*) loads its module on first use, so a command maps exactly the
// libraries it uses (docs/design.md §8.1).
//
// A module's table is a struct of function pointers with a `kAbi` number; the module exports
//     extern "C" const void* plateau_module_<name>(std::uint32_t abi, std::size_t size);
// returning the table when both match (PLATEAU_MODULE_EXPORT below), null otherwise.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace plateau::modules {

/// The table of module `name`, loading plateau_<name>.so on the first call (thread-safe).
/// Throws plateau::Error naming the file and the loader's message when it cannot be loaded.
const void* load(const char* name, std::uint32_t abi, std::size_t table_size);

/// The table of module `name` as type T (T::kAbi, sizeof(T) are checked once).
template <class T>
const T& table(const char* name) {
    static const T* t = static_cast<const T*>(load(name, T::kAbi, sizeof(T)));
    return *t;
}

/// True when module `name` is loaded in this process.
bool is_loaded(const char* name);

/// The directory modules are loaded from (".../plateau" beside libplateau_core.so).
std::string directory();

/// Every shared object mapped into this process (the executable first), in load order.
std::vector<std::string> loaded_objects();

}  // namespace plateau::modules

/// Defines the entry point of module `name` returning `table` (an object of type `Type`).
#define PLATEAU_MODULE_EXPORT(name, Type, table)                                                      \
    extern "C" __attribute__((visibility("default"))) const void* plateau_module_##name(std::uint32_t abi, \
                                                                                         std::size_t size) { \
        return abi == Type::kAbi && size == sizeof(Type) ? static_cast<const void*>(&(table)) : nullptr;     \
    }
