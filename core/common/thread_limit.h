// Plateau — a scoped limit on the worker threads of the parallel loops (oneTBB), for commands
// with a --threads option; the loops' results never depend on it.
#pragma once

#include <memory>

namespace plateau {

class ThreadLimit {
public:
    /// threads ≤ 0: no limit (all cores).
    explicit ThreadLimit(long threads);
    ~ThreadLimit();
    ThreadLimit(const ThreadLimit&) = delete;
    ThreadLimit& operator=(const ThreadLimit&) = delete;

private:
    struct Impl;
    std::unique_ptr<Impl> m_impl;
};

}  // namespace plateau
