// kernels/executor.cpp: the serial and oneTBB executors.
#include "mpsquake/executor.hpp"

#include <algorithm>
#include <memory>
#include <tbb/blocked_range.h>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>
#include <tbb/partitioner.h>
#include <tbb/task_arena.h>

namespace mpsquake {

void serial_executor::parallel_for(std::size_t n, std::size_t grain, range_fn body) {
  grain = std::max<std::size_t>(grain, 1);
  for (std::size_t b = 0; b < n; b += grain) body(b, std::min(n, b + grain));
}

struct tbb_executor::impl {
  // oneTBB caps its workers at cores - 1 unless told otherwise: an executor
  // asked for more threads than cores raises the cap while it lives.
  std::unique_ptr<tbb::global_control> allow;
  tbb::task_arena arena;
  unsigned threads = 1;
};

tbb_executor::tbb_executor(unsigned threads) : impl_(std::make_unique<impl>()) {
  const int t = threads == 0 ? tbb::this_task_arena::max_concurrency() : int(threads);
  if (std::size_t(t) > tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism))
    impl_->allow = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism,
                                                         std::size_t(t));
  impl_->arena.initialize(t);
  impl_->threads = unsigned(t);
}
tbb_executor::~tbb_executor() = default;
unsigned tbb_executor::concurrency() const noexcept { return impl_->threads; }

void tbb_executor::parallel_for(std::size_t n, std::size_t grain, range_fn body) {
  grain = std::max<std::size_t>(grain, 1);
  // a small range in too few chunks leaves a worker idle (5 chunks on 2
  // workers: 3 against 2): halve the chunk while it stays a multiple of 16
  // (grain % 32 == 0), until there are 4 per worker
  while (grain % 32 == 0 && (n + grain - 1) / grain < 4 * std::size_t(impl_->threads)) grain /= 2;
  const std::size_t chunks = (n + grain - 1) / grain;
  auto run = [&] {
    tbb::parallel_for(
        tbb::blocked_range<std::size_t>(0, chunks, 1),
        [&](const tbb::blocked_range<std::size_t>& r) {
          body(r.begin() * grain, std::min(n, r.end() * grain));
        },
        tbb::static_partitioner{});
  };
  impl_->arena.execute(run);  // runs in place when called from inside the arena
}

void tbb_executor::run_impl(range_fn f) {
  impl_->arena.execute([&] { f(0, 0); });
}

}  // namespace mpsquake
