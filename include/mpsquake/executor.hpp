// mpsquake/executor.hpp: how the library runs loops in parallel without
// owning threads.
//
// An executor runs `body(begin, end)` over disjoint chunks that cover
// [0, n), every chunk boundary a multiple of `grain`, and returns when all
// are done. The library calls it only for outer loops over particles; the
// kernels write nothing outside their chunk, so any executor, any chunking
// and any number of workers give bitwise the same results. A host solver
// implements this interface on its own job system (Jolt's JobSystem, Box2D's
// task callbacks work the same way); serial_executor and tbb_executor are the
// two adapters shipped here.
//
// A solver's step is a table of stages (mpsquake/step_table.hpp); the
// executor turns it into a plan (executor::plan): by default the stages run
// in table order, each stage's loops through parallel_for; tbb_executor
// builds a oneTBB flow graph whose edges are the stages' dependencies. Every
// plan gives bitwise the same state.
#pragma once
#include <cstddef>
#include <cstdint>
#include <memory>
#include <type_traits>
#include <utility>

namespace mpsquake {

/// A non-owning reference to a callable void(size_t begin, size_t end).
class range_fn {
 public:
  template <class F, class = std::enable_if_t<!std::is_same_v<std::decay_t<F>, range_fn>>>
  range_fn(F&& f) noexcept  // NOLINT: implicit by design
      : obj_(const_cast<void*>(static_cast<const void*>(&f))),
        call_([](void* o, std::size_t b, std::size_t e) { (*static_cast<std::remove_reference_t<F>*>(o))(b, e); }) {}
  void operator()(std::size_t b, std::size_t e) const { call_(obj_, b, e); }

 private:
  void* obj_;
  void (*call_)(void*, std::size_t, std::size_t);
};

class executor;

/// The stages of one step, as an executor sees them: stage k may start once
/// every stage j < k with bit j set in after(k) is complete (so table order
/// is always a valid order, and at most 64 stages).
class stage_list {
 public:
  virtual std::size_t size() const noexcept = 0;
  virtual std::uint64_t after(std::size_t k) const noexcept = 0;
  /// Runs stage k to completion, its parallel loops through `ex`.
  virtual void run(std::size_t k, executor& ex) = 0;

 protected:
  ~stage_list() = default;
};

/// A stage_list made ready to run, once per call of run() (one step).
class stage_plan {
 public:
  virtual ~stage_plan() = default;
  /// Runs every stage; returns when all are done. An exception thrown by a
  /// stage is rethrown here (the stages that did not start are skipped) and
  /// the plan stays usable.
  virtual void run() = 0;
};

class executor {
 public:
  virtual ~executor() = default;
  /// Number of workers that may run chunks at once.
  virtual unsigned concurrency() const noexcept = 0;
  /// Calls body(begin, end) on chunks covering [0, n): chunks of `grain`
  /// (the last one shorter). tbb_executor halves the grain for a small n
  /// while it is a multiple of 32, until every worker has 4 chunks: the
  /// chunks stay multiples of 16 (the kernels' padding) when grain is one.
  virtual void parallel_for(std::size_t n, std::size_t grain, range_fn body) = 0;
  /// A plan for `stages` (which must outlive it). The default runs the
  /// stages in order on the calling thread, each one's loops through
  /// parallel_for: a host executor needs nothing more.
  virtual std::unique_ptr<stage_plan> plan(stage_list& stages);
};

/// Runs every chunk on the calling thread, in order.
class serial_executor final : public executor {
 public:
  unsigned concurrency() const noexcept override { return 1; }
  void parallel_for(std::size_t n, std::size_t grain, range_fn body) override;
};

/// oneTBB adapter: a task_arena of `threads` workers (0: all cores), static
/// chunking of `grain`-aligned blocks.
class tbb_executor final : public executor {
 public:
  explicit tbb_executor(unsigned threads = 0);
  ~tbb_executor() override;
  tbb_executor(const tbb_executor&) = delete;
  tbb_executor& operator=(const tbb_executor&) = delete;
  unsigned concurrency() const noexcept override;
  void parallel_for(std::size_t n, std::size_t grain, range_fn body) override;
  /// A oneTBB flow graph in this executor's arena: one continue_node per
  /// stage, an edge for every bit of stage_list::after. A chain (each stage
  /// after the one before only) runs in order in the arena, without a graph.
  std::unique_ptr<stage_plan> plan(stage_list& stages) override;

 private:
  struct impl;
  std::unique_ptr<impl> impl_;
};

}  // namespace mpsquake
