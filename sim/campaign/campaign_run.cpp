// sim/campaign/campaign_run.cpp: running a campaign in one process
// (run_campaign), its report and the merge of shards.
//
// One oneTBB arena of `threads` workers runs `threads` slots; each slot
// takes the next sample not done (largest estimated cost first, so the
// long ones do not start last) and runs it. A sample below
// `serial_particles` runs serially on its slot's thread: a 300-particle
// sample would spend more on a thread team than on its step. A larger one
// runs its loops through the arena's executor, in place, isolated
// (this_task_arena::isolate: a waiting slot does not pick up another
// sample inside its own), so the workers of slots with nothing left help
// the samples still running. The store is written by whichever slot
// finishes, one at a time (a mutex, taken once per sample, never in a step).
#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <tbb/blocked_range.h>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>
#include <tbb/partitioner.h>
#include <tbb/task_arena.h>
#include <tbb/task_group.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <functional>
#include <cstdio>
#include <cstdlib>
#include <mutex>
#include <sqlite3.h>
#include <thread>

#include "mpsquake/executor.hpp"
#include "mpsquake/sim/campaign.hpp"
#include "mpsquake/sim/run_estimate.hpp"
#include "slots.hpp"
#include "store.hpp"

namespace mpsquake {

namespace {

constexpr std::size_t serial_particles = 8192;

std::string fmt_duration(double s) {
  char b[32];
  if (!std::isfinite(s)) return "?";
  if (s < 120) std::snprintf(b, sizeof b, "%.0f s", s);
  else if (s < 7200) std::snprintf(b, sizeof b, "%dm%02ds", int(s) / 60, int(s) % 60);
  else std::snprintf(b, sizeof b, "%dh%02dm", int(s) / 3600, int(s) / 60 % 60);
  return b;
}

// DIR/.campaign.lock, held while the campaign runs
class folder_lock {
 public:
  explicit folder_lock(const std::filesystem::path& dir) {
    const std::filesystem::path lp = dir / ".campaign.lock";
    fd_ = ::open(lp.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd_ < 0) throw std::runtime_error(lp.string() + ": cannot create the campaign's lock file");
    if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
      ::close(fd_);
      throw std::runtime_error(dir.string() + ": another campaign is running in this folder (it holds " + lp.string() +
                               "); wait for it or use another --out");
    }
  }
  ~folder_lock() { ::close(fd_); }
  folder_lock(const folder_lock&) = delete;
  folder_lock& operator=(const folder_lock&) = delete;

 private:
  int fd_ = -1;
};

// A line every progress_interval seconds from a thread of its own, until stop().
class progress_line {
 public:
  progress_line(const campaign_options& opt, std::function<void()> print) {
    if (!opt.progress) return;
    t_ = std::thread([this, dt = opt.progress_interval, print = std::move(print)] {
      std::unique_lock<std::mutex> l(m_);
      while (!cv_.wait_for(l, std::chrono::duration<double>(dt), [&] { return over_; })) print();
    });
  }
  ~progress_line() { stop(); }
  progress_line(const progress_line&) = delete;
  progress_line& operator=(const progress_line&) = delete;
  void stop() {
    if (!t_.joinable()) return;
    {
      std::lock_guard<std::mutex> l(m_);
      over_ = true;
    }
    cv_.notify_all();
    t_.join();
  }

 private:
  std::mutex m_;
  std::condition_variable cv_;
  bool over_ = false;
  std::thread t_;
};

std::string this_host() {
  char b[256] = {};
  ::gethostname(b, sizeof b - 1);
  return std::string(b) + ":" + std::to_string(::getpid());
}


// The loops of a large sample, run in place in the campaign's one arena
// (called from a slot inside it): chunks of `grain` as tbb_executor makes
// them, one task each, stolen by whichever worker is free.
class arena_executor final : public executor {
 public:
  explicit arena_executor(unsigned threads) : threads_(threads) {}
  unsigned concurrency() const noexcept override { return threads_; }
  void parallel_for(std::size_t n, std::size_t grain, range_fn body) override {
    grain = std::max<std::size_t>(grain, 1);
    while (grain % 32 == 0 && (n + grain - 1) / grain < 4 * std::size_t(threads_)) grain /= 2;
    const std::size_t chunks = (n + grain - 1) / grain;
    tbb::parallel_for(
        tbb::blocked_range<std::size_t>(0, chunks, 1),
        [&](const tbb::blocked_range<std::size_t>& r) {
          for (std::size_t c = r.begin(); c != r.end(); ++c) body(c * grain, std::min(n, (c + 1) * grain));
        },
        tbb::simple_partitioner{});
  }

 private:
  unsigned threads_;
};

}  // namespace

unsigned detail::campaign_threads(unsigned threads) {
  return threads ? threads : unsigned(tbb::this_task_arena::max_concurrency());
}

void detail::run_slots(const campaign_spec& spec, const campaign_options& opt, unsigned threads, unsigned slots,
                       const std::function<const campaign_sample*()>& take,
                       const std::function<void(const campaign_sample&, const sample_result&)>& give,
                       std::atomic<double>* running) {
  // more threads than cores: raise oneTBB's cap (it keeps cores - 1 workers) while the campaign runs
  std::unique_ptr<tbb::global_control> allow;
  if (threads > tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism))
    allow = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism, threads);
  arena_executor ex(threads);
  const auto slot = [&] {
    while (const campaign_sample* s = take()) {
      sample_result r;
      if (s->particles < serial_particles)
        r = run_sample(spec, *s, opt.out, nullptr, opt.stop, running);
      else
        tbb::this_task_arena::isolate([&] { r = run_sample(spec, *s, opt.out, &ex, opt.stop, running); });
      give(*s, r);
    }
  };
  tbb::task_arena arena{static_cast<int>(threads)};
  arena.execute([&] {
    tbb::task_group tg;
    for (unsigned i = 0; i < slots; ++i) tg.run(slot);
    tg.wait();
  });
}

std::vector<const campaign_sample*> detail::samples_to_run(const campaign_spec& spec, const campaign_store& store,
                                                           const campaign_options& opt, campaign_summary& sum) {
  std::vector<const campaign_sample*> todo;
  for (const campaign_sample& s : spec.expanded) {
    if (!in_shard(s, opt.shard, opt.shards)) continue;
    ++sum.samples;
    auto it = store.statuses().find(s.hash);
    const sample_status st = it == store.statuses().end() ? sample_status::pending : it->second;
    if (st == sample_status::done || st == sample_status::unstable || (st == sample_status::failed && !opt.retry_failed)) {
      ++sum.skipped;
      continue;
    }
    todo.push_back(&s);
  }
  // the costliest first (the order does not change any result)
  std::stable_sort(todo.begin(), todo.end(),
                   [](const campaign_sample* a, const campaign_sample* b) { return a->particle_steps > b->particle_steps; });
  if (opt.limit && todo.size() > opt.limit) todo.resize(opt.limit);
  return todo;
}

void parse_shard(const std::string& text, int& shard, int& shards, const std::string& what) {
  const auto slash = text.find('/');
  if (slash != std::string::npos) {
    const std::string a = text.substr(0, slash), b = text.substr(slash + 1);
    char* e1 = nullptr;
    char* e2 = nullptr;
    const long k = std::strtol(a.c_str(), &e1, 10), n = std::strtol(b.c_str(), &e2, 10);
    if (!a.empty() && !b.empty() && *e1 == '\0' && *e2 == '\0' && n >= 1 && k >= 1 && k <= n && n <= 100000) {
      shard = int(k - 1);
      shards = int(n);
      return;
    }
  }
  throw std::invalid_argument(what + text + ": expected k/N with 1 <= k <= N (e.g. 2/8)");
}

bool in_shard(const campaign_sample& s, int shard, int shards) noexcept {
  return shards <= 1 || int(s.index % std::size_t(shards)) == shard;
}

campaign_summary run_campaign(const campaign_spec& spec, const campaign_options& opt) {
  using clock = std::chrono::steady_clock;
  const auto t0 = clock::now();
  std::filesystem::create_directories(opt.out);
  folder_lock lock(opt.out);
  detail::campaign_store store(opt.out / "campaign.sqlite", spec, opt.shard, opt.shards, opt.keep_other_rows);
  const std::string host = opt.host.empty() ? this_host() : opt.host;

  campaign_summary sum;
  const std::vector<const campaign_sample*> todo = detail::samples_to_run(spec, store, opt, sum);

  const unsigned threads = detail::campaign_threads(opt.threads);
  unsigned slots = threads;
  // no more samples at once than the memory holds
  double mem = 0;
  for (const auto* s : todo) mem = std::max(mem, s->memory_bytes);
  const double avail = machine_limits({}).memory_bytes;
  if (mem > 0 && avail > 0) slots = std::max(1u, std::min<unsigned>(slots, unsigned(avail / mem)));
  double est_total = 0;
  for (const auto* s : todo) est_total += s->particle_steps;

  std::mutex store_mu;  // one writer: taken once per sample, never in a step
  std::atomic<std::size_t> next{0}, running{0}, finished{0}, failed{0};
  std::atomic<double> psteps_done{0}, est_done{0};
  std::atomic<double> running_psteps{0};  // the running samples' particle-steps so far
  const auto take = [&]() -> const campaign_sample* {
    if (opt.stop && opt.stop->load()) return nullptr;
    const std::size_t k = next.fetch_add(1);
    if (k >= todo.size()) return nullptr;
    std::lock_guard<std::mutex> g(store_mu);
    store.mark_running(*todo[k], host);
    ++running;
    return todo[k];
  };
  const auto give = [&](const campaign_sample& s, const sample_result& r) {
    --running;
    if (r.status == sample_status::pending) return;  // stopped: left running in the store, resumed next time
    std::lock_guard<std::mutex> g(store_mu);
    store.record(s, r, host);
    ++finished;
    if (r.status != sample_status::done) {
      ++failed;
      std::fprintf(stderr, "campaign: sample %zu %s: %s\n", s.index, status_name(r.status), r.message.c_str());
    }
    if (r.status == sample_status::done) ++sum.done;
    else if (r.status == sample_status::unstable) ++sum.unstable;
    else ++sum.failed;
    psteps_done = psteps_done.load() + r.particle_steps;
    est_done = est_done.load() + s.particle_steps;
  };

  progress_line progress(opt, [&] {
    const double el = std::chrono::duration<double>(clock::now() - t0).count();
    // the running samples count with the particle-steps they have made (the
    // estimate's units), so a long sample shows progress before it ends
    const double now = std::max(0.0, running_psteps.load());
    const double rate = (psteps_done.load() + now) / el;
    const double frac = est_total > 0 ? std::min(0.999, (est_done.load() + now) / est_total) : 0;
    std::fprintf(stderr,
                 "%s: %zu/%zu done, %zu running, %zu failed or unstable, %.0f samples/h, %.3g "
                 "particle-steps/s, elapsed %s, ETA %s\n", opt.progress_label.c_str(),
                 sum.skipped + finished.load(), sum.samples, running.load(), failed.load(),
                 3600.0 * double(finished.load()) / el, rate, fmt_duration(el).c_str(),
                 frac > 0 ? fmt_duration(el * (1 - frac) / frac).c_str() : "?");
  });
  if (opt.progress && opt.banner)
    std::fprintf(stderr, "campaign: %zu samples (%zu done before), %zu to run, %u at once, store %s\n", sum.samples,
                 sum.skipped, todo.size(), slots, store.file().c_str());
  std::exception_ptr fault;
  try {
    detail::run_slots(spec, opt, threads, slots, take, give, &running_psteps);
  } catch (...) {
    fault = std::current_exception();
  }
  progress.stop();
  if (fault) std::rethrow_exception(fault);
  sum.run = finished.load();
  sum.particle_steps = psteps_done.load();
  sum.wall_s = std::chrono::duration<double>(clock::now() - t0).count();
  sum.stopped = opt.stop && opt.stop->load();
  return sum;
}

}  // namespace mpsquake
