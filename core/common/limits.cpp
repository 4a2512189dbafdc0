#include "common/limits.h"

#include <sys/resource.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <string>

#include "common/error.h"

namespace plateau::limits {

std::uint64_t available_memory_bytes() {
    std::uint64_t avail = 0;
    std::ifstream in("/proc/meminfo");
    std::string key;
    std::uint64_t kb = 0;
    std::string unit;
    while (in >> key >> kb) {
        std::getline(in, unit);
        if (key == "MemAvailable:") {
            avail = kb * 1024;
            break;
        }
    }
    for (int which : {RLIMIT_AS, RLIMIT_DATA}) {
        rlimit rl{};
        if (getrlimit(which, &rl) == 0 && rl.rlim_cur != RLIM_INFINITY) {
            const auto lim = static_cast<std::uint64_t>(rl.rlim_cur);
            if (avail == 0 || lim < avail) avail = lim;
        }
    }
    return avail;
}

std::uint64_t resident_bytes() {
    std::ifstream in("/proc/self/statm");
    std::uint64_t size = 0, resident = 0;
    const long page = sysconf(_SC_PAGESIZE);
    if (!(in >> size >> resident) || page <= 0) return 0;
    return resident * static_cast<std::uint64_t>(page);
}

std::uint64_t peak_resident_bytes() {
    rusage ru{};
    if (getrusage(RUSAGE_SELF, &ru) != 0 || ru.ru_maxrss <= 0) return 0;
    return static_cast<std::uint64_t>(ru.ru_maxrss) * 1024;  // Linux reports kilobytes
}

std::string format_bytes(double bytes) {
    char buf[64];
    if (bytes >= 1e9)
        std::snprintf(buf, sizeof buf, "%.1f GB", bytes / 1e9);
    else
        std::snprintf(buf, sizeof buf, "%.0f MB", bytes / 1e6);
    return buf;
}

void check_memory(double bytes, const std::string& what) {
    const std::uint64_t avail = available_memory_bytes();
    if (avail == 0 || bytes <= static_cast<double>(avail)) return;
    throw Error(what + " needs " + format_bytes(bytes) + " of memory, but only " +
                format_bytes(static_cast<double>(avail)) + " are available");
}

}  // namespace plateau::limits
