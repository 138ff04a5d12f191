// mpsquake/step_table.hpp: a solver's step as a table of stages.
//
// Each solver describes its step as a constant table (elastic_solver::
// stages(), failure_solver::stages()): per stage a name that says what it
// does, the arrays it reads and writes (a bit set over the solver's list of
// arrays, array_names()), and its body:
//
//   once(solver)          on one thread, first; returns false to skip the
//                         chunks in this step (a quiet stage pays no loop)
//   chunk(solver, b, e)   then over chunks covering the particles [0, stride)
//                         through executor::parallel_for; it writes only the
//                         entries of its chunk
//   timer(solver)         the failure_timings field the stage's wall time is
//                         added to (null: none)
//   needed(solver)        false: the stage has nothing to do for this solver
//                         (e.g. no viscous boundary) and is left out
//
// The dependencies are not written down: stage k runs after every earlier
// stage j that writes an array k reads or writes, or reads an array k writes
// (read-after-write, write-after-write, write-after-read); the edges kept
// are those not implied by others. Stages with no such conflict may run at
// the same time: they touch disjoint arrays, so
// the order does not change a bit. step_table is the stage_list an executor
// makes its plan from (executor::plan). docs/step-graph.md shows the tables
// (tests/sim/test_step_table.cpp checks them against the code).
#pragma once
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <initializer_list>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "mpsquake/executor.hpp"

namespace mpsquake {

/// A set of a step's arrays: bit a for array a of the solver's list.
using array_set = std::uint64_t;

template <class E>
constexpr array_set arrays(std::initializer_list<E> list) {
  array_set s = 0;
  for (E e : list) s |= array_set(1) << unsigned(e);
  return s;
}

template <class Ctx>
struct stage {
  const char* name;
  array_set reads = 0;
  array_set writes = 0;
  bool (*once)(Ctx&) = nullptr;
  void (*chunk)(Ctx&, std::size_t begin, std::size_t end) = nullptr;
  double* (*timer)(Ctx&) = nullptr;
  bool (*needed)(const Ctx&) = nullptr;
};

/// True if stage b (later in the table) must wait for stage a.
constexpr bool must_follow(array_set a_reads, array_set a_writes, array_set b_reads, array_set b_writes) {
  return (a_writes & (b_reads | b_writes)) != 0 || (a_reads & b_writes) != 0;
}

/// after[k]: bit j set if stage k waits for stage j (of `st`, j < k): every
/// stage it must follow, less those another one it waits for already
/// follows (the transitive reduction: the graph's edges).
template <class Ctx>
std::vector<std::uint64_t> stage_dependencies(std::span<const stage<Ctx>> st) {
  std::vector<std::uint64_t> after(st.size(), 0), before(st.size(), 0);  // before: all ancestors
  for (std::size_t k = 0; k < st.size(); ++k) {
    std::uint64_t must = 0;
    for (std::size_t j = 0; j < k; ++j)
      if (must_follow(st[j].reads, st[j].writes, st[k].reads, st[k].writes)) must |= std::uint64_t(1) << j;
    std::uint64_t implied = 0;
    for (std::size_t j = 0; j < k; ++j)
      if (must >> j & 1) implied |= before[j];
    after[k] = must & ~implied;
    before[k] = must | implied;
  }
  return after;
}

/// One row of a step's table as docs/step-graph.md shows it: lists joined by
/// ", ", "-" for none; `after` gives the 1-based numbers of the stages it
/// waits for (stage_dependencies).
struct stage_row {
  std::string name, reads, writes, after;
};

template <class Ctx>
std::vector<stage_row> describe(std::span<const stage<Ctx>> st, std::span<const char* const> names) {
  auto list = [&](array_set s) {
    std::string o;
    for (std::size_t a = 0; a < names.size(); ++a)
      if (s >> a & 1) o += (o.empty() ? "" : ", ") + std::string(names[a]);
    return o.empty() ? std::string("-") : o;
  };
  const std::vector<std::uint64_t> after = stage_dependencies(st);
  std::vector<stage_row> rows;
  for (std::size_t k = 0; k < st.size(); ++k) {
    std::string a;
    for (std::size_t j = 0; j < k; ++j)
      if (after[k] >> j & 1) a += (a.empty() ? "" : ", ") + std::to_string(j + 1);
    rows.push_back({st[k].name, list(st[k].reads), list(st[k].writes), a.empty() ? "-" : a});
  }
  return rows;
}

/// The stages of `all` that `ctx` needs, bound to it: what executor::plan
/// takes. `n` particles in chunks of `grain` for the chunk bodies.
template <class Ctx>
class step_table final : public stage_list {
 public:
  step_table(std::span<const stage<Ctx>> all, Ctx& ctx, std::size_t n, std::size_t grain)
      : ctx_(ctx), n_(n), grain_(grain) {
    for (const stage<Ctx>& s : all)
      if (!s.needed || s.needed(ctx)) active_.push_back(s);
    if (active_.size() > 64) throw std::length_error("step_table: more than 64 stages");
    after_ = stage_dependencies(std::span<const stage<Ctx>>(active_));
    for (const stage<Ctx>& s : active_) timers_.push_back(s.timer ? s.timer(ctx) : nullptr);
  }
  std::size_t size() const noexcept override { return active_.size(); }
  std::uint64_t after(std::size_t k) const noexcept override { return after_[k]; }
  void run(std::size_t k, executor& ex) override {
    const stage<Ctx>& s = active_[k];
    const auto t0 = timers_[k] ? std::chrono::steady_clock::now() : std::chrono::steady_clock::time_point{};
    const bool go = s.once ? s.once(ctx_) : true;
    if (go && s.chunk) {
      Ctx& c = ctx_;
      auto* body = s.chunk;
      ex.parallel_for(n_, grain_, [&c, body](std::size_t b, std::size_t e) { body(c, b, e); });
    }
    if (timers_[k]) *timers_[k] += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }

 private:
  std::vector<stage<Ctx>> active_;
  std::vector<std::uint64_t> after_;
  std::vector<double*> timers_;
  Ctx& ctx_;
  std::size_t n_, grain_;
};

}  // namespace mpsquake
