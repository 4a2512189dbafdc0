// The scheme tables are built once per process for every distinct set of parameters, and the
// on-disk cache returns a table only for exactly the parameters (and program) that made it.
#include "spectral/table_cache.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <thread>

#include "spectral/scheme.h"

using namespace plateau;
using namespace plateau::spectral;
namespace fs = std::filesystem;

namespace {
// Small lut specs (du, n_cos, u_max) so that each test builds its own tables quickly.
std::unique_ptr<Scheme> lut(const std::string& spec, double n = 1.33) {
    SchemeOptions o;
    o.ior = optics::IorModel::constant(n);
    return make_scheme(spec, o);
}

fs::path scratch() {
    const fs::path dir = fs::temp_directory_path() / ("plateau_table_cache_" + std::to_string(::getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir);
    return dir;
}

struct ScopedCacheDir {
    explicit ScopedCacheDir(const fs::path& dir) { ::setenv("PLATEAU_CACHE_DIR", dir.c_str(), 1); }
    ~ScopedCacheDir() { ::unsetenv("PLATEAU_CACHE_DIR"); }
};
}  // namespace

TEST(TableCache, TableOutlivesTheSchemeThatBuiltIt) {
    // A scene validates its scheme (and drops it) before it builds the one it renders with: the
    // second must not rebuild the table.
    const int before = table_cache_stats().built;
    lut("lut:8,9,2000").reset();
    const auto again = lut("lut:8,9,2000");
    EXPECT_EQ(table_cache_stats().built, before + 1);
    EXPECT_GE(table_cache_stats().reused, 1);
}

TEST(TableCache, EveryParameterMakesItsOwnTable) {
    const int before = table_cache_stats().built;
    const auto a = lut("lut:8,9,2100"), b = lut("lut:8,9,2100.5"), c = lut("lut:8,9,2100", 1.34);
    EXPECT_EQ(table_cache_stats().built, before + 3);
    // Different tables give different colours for the same film.
    EXPECT_NE(a->film(300, 0.7).R.y, c->film(300, 0.7).R.y);
}

TEST(TableCache, DiskCacheReturnsTheSameTableForTheSameParametersOnly) {
    const fs::path dir = scratch();
    const ScopedCacheDir env(dir);
    const auto first = lut("lut:8,9,2200");
    ASSERT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 1);
    const auto stats0 = table_cache_stats();
    table_cache_forget_memory();
    const auto second = lut("lut:8,9,2200");
    EXPECT_EQ(table_cache_stats().read_from_disk, stats0.read_from_disk + 1);
    EXPECT_EQ(table_cache_stats().built, stats0.built);
    for (double d : {0.0, 37.5, 410.0, 1999.0})
        for (double ci : {1.0, 0.55, 0.1}) {
            EXPECT_EQ(first->film(d, ci).R.x, second->film(d, ci).R.x);
            EXPECT_EQ(first->film(d, ci).R.z, second->film(d, ci).R.z);
        }
    // Another index: never the file on disk.
    table_cache_forget_memory();
    const auto other = lut("lut:8,9,2200", 1.34);
    EXPECT_EQ(table_cache_stats().built, stats0.built + 1);
    EXPECT_EQ(table_cache_stats().read_from_disk, stats0.read_from_disk + 1);
}

TEST(TableCache, DamagedCacheFileIsRebuilt) {
    const fs::path dir = scratch();
    const ScopedCacheDir env(dir);
    const auto first = lut("lut:8,9,2300");
    const fs::path file = fs::directory_iterator(dir)->path();
    fs::resize_file(file, fs::file_size(file) / 2);
    table_cache_forget_memory();
    const auto stats0 = table_cache_stats();
    const auto second = lut("lut:8,9,2300");
    EXPECT_EQ(table_cache_stats().built, stats0.built + 1);
    EXPECT_EQ(second->film(120, 0.8).R.y, first->film(120, 0.8).R.y);
}

TEST(TableCache, LongBuildSaysWhatItBuilds) {
    testing::internal::CaptureStderr();
    const auto slow = cached_table<int>("slow-test-table", "the slow test table", [] {
        std::this_thread::sleep_for(std::chrono::milliseconds(1300));
        return std::make_shared<const int>(7);
    });
    const auto fast = cached_table<int>("fast-test-table", "the fast test table",
                                        [] { return std::make_shared<const int>(8); });
    const std::string err = testing::internal::GetCapturedStderr();
    EXPECT_EQ(*slow, 7);
    EXPECT_EQ(*fast, 8);
    EXPECT_NE(err.find("plateau: building the slow test table ..."), std::string::npos) << err;
    EXPECT_NE(err.find("plateau: built the slow test table in"), std::string::npos) << err;
    EXPECT_EQ(err.find("fast test table"), std::string::npos) << err;
}
