#include "common/thread_limit.h"

#include <tbb/global_control.h>

namespace plateau {

struct ThreadLimit::Impl {
    tbb::global_control control;
};

ThreadLimit::ThreadLimit(long threads) {
    if (threads > 0)
        m_impl.reset(
            new Impl{tbb::global_control(tbb::global_control::max_allowed_parallelism, static_cast<size_t>(threads))});
}

ThreadLimit::~ThreadLimit() = default;

}  // namespace plateau
