// kernels/executor.cpp: the serial and oneTBB executors.
#include "mpsquake/executor.hpp"

#include <algorithm>
#include <memory>
#include <vector>
#include <tbb/blocked_range.h>
#include <tbb/flow_graph.h>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>
#include <tbb/partitioner.h>
#include <tbb/task_arena.h>

namespace mpsquake {

namespace {
// The default plan: the stages in table order on the calling thread.
class in_order_plan final : public stage_plan {
 public:
  in_order_plan(executor& ex, stage_list& s) : ex_(ex), s_(s) {}
  void run() override {
    for (std::size_t k = 0; k < s_.size(); ++k) s_.run(k, ex_);
  }

 private:
  executor& ex_;
  stage_list& s_;
};
}  // namespace

std::unique_ptr<stage_plan> executor::plan(stage_list& stages) {
  return std::make_unique<in_order_plan>(*this, stages);
}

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

namespace {
// The oneTBB plan: a flow graph of continue_nodes, one per stage, built (and
// destroyed) in the executor's arena. A stage's loops run through
// tbb_executor::parallel_for, in place in the arena.
class flow_graph_plan final : public stage_plan {
  using node = tbb::flow::continue_node<tbb::flow::continue_msg>;

 public:
  flow_graph_plan(tbb::task_arena& arena, executor& ex, stage_list& s) : arena_(arena), ex_(ex), s_(s) {
    arena_.execute([&] { build(); });
  }
  ~flow_graph_plan() override {
    arena_.execute([&] { nodes_.clear(); g_.reset(); });
  }
  void run() override {
    try {
      arena_.execute([&] {
        for (node* r : roots_) r->try_put(tbb::flow::continue_msg());
        g_->wait_for_all();
      });
    } catch (...) {  // a stage threw: the graph is cancelled; a new one for the next step
      arena_.execute([&] {
        nodes_.clear();
        g_.reset();
        build();
      });
      throw;
    }
  }

 private:
  void build() {
    g_ = std::make_unique<tbb::flow::graph>();
    roots_.clear();
    for (std::size_t k = 0; k < s_.size(); ++k) {
      nodes_.push_back(std::make_unique<node>(*g_, [this, k](const tbb::flow::continue_msg&) { s_.run(k, ex_); }));
      const std::uint64_t a = s_.after(k);
      if (a == 0) roots_.push_back(nodes_.back().get());
      for (std::size_t j = 0; j < k; ++j)
        if (a >> j & 1) tbb::flow::make_edge(*nodes_[j], *nodes_[k]);
    }
  }
  tbb::task_arena& arena_;
  executor& ex_;
  stage_list& s_;
  std::unique_ptr<tbb::flow::graph> g_;
  std::vector<std::unique_ptr<node>> nodes_;
  std::vector<node*> roots_;
};


// A chain (every stage waits for the one before, and only for it) has nothing
// to run side by side: its stages run in order inside one entry into the
// arena, without the graph's tasks.
class arena_chain_plan final : public stage_plan {
 public:
  arena_chain_plan(tbb::task_arena& arena, executor& ex, stage_list& s) : arena_(arena), ex_(ex), s_(s) {}
  void run() override {
    arena_.execute([&] {
      for (std::size_t k = 0; k < s_.size(); ++k) s_.run(k, ex_);
    });
  }

 private:
  tbb::task_arena& arena_;
  executor& ex_;
  stage_list& s_;
};
}  // namespace

std::unique_ptr<stage_plan> tbb_executor::plan(stage_list& stages) {
  bool chain = true;
  for (std::size_t k = 1; k < stages.size(); ++k)
    chain = chain && stages.after(k) == std::uint64_t(1) << (k - 1);
  if (chain) return std::make_unique<arena_chain_plan>(impl_->arena, *this, stages);
  return std::make_unique<flow_graph_plan>(impl_->arena, *this, stages);
}

}  // namespace mpsquake
