// sim/campaign/campaign_mpi.cpp: run_campaign_mpi (campaign_mpi.hpp).
//
// Messages: a worker's slot sends a request (sample -1) and receives WORK
// (a sample's position in the expanded list) or STOP; it sends the result
// of a sample as its own message (no reply), and the rank says it is done
// (sample -2) when all its slots have stopped. One MPI call sequence at a time per rank (a mutex around
// the send and its reply; MPI_THREAD_SERIALIZED), none inside a step.
// Rank 0 polls (MPI_Iprobe) so that it can print progress while it waits.
#include "campaign_mpi.hpp"

#include <mpi.h>
#include <tbb/task_arena.h>
#include <tbb/task_group.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <mutex>
#include <thread>

#include "mpsquake/executor.hpp"
#include "slots.hpp"
#include "store.hpp"

namespace mpsquake {

namespace {

enum tag : int { t_request = 1, t_work = 2, t_stop = 3 };

// a sample_result as bytes and back
struct bytes_out {
  std::string b;
  template <class T> void pod(const T& x) { b.append(reinterpret_cast<const char*>(&x), sizeof x); }
  void str(const std::string& s) {
    pod(std::uint64_t(s.size()));
    b += s;
  }
};
struct bytes_in {
  const std::string& b;
  std::size_t p = 0;
  template <class T> void pod(T& x) {
    if (p + sizeof x > b.size()) throw std::runtime_error("campaign (MPI): a truncated message");
    std::memcpy(&x, b.data() + p, sizeof x);
    p += sizeof x;
  }
  void str(std::string& s) {
    std::uint64_t n = 0;
    pod(n);
    if (p + n > b.size()) throw std::runtime_error("campaign (MPI): a truncated message");
    s.assign(b.data() + p, n);
    p += n;
  }
};

std::string pack(std::int64_t sample, const sample_result* r) {
  bytes_out o;
  o.pod(sample);
  if (!r) return o.b;
  o.pod(int(r->status));
  o.str(r->message);
  o.pod(std::uint64_t(r->metrics.size()));
  for (double m : r->metrics) o.pod(m);
  o.pod(r->wall_s);
  o.pod(r->particle_steps);
  o.pod(r->steps);
  o.pod(r->t_end);
  o.pod(r->early_stop);
  o.pod(r->resumed);
  o.str(r->series);
  return o.b;
}

std::int64_t unpack(const std::string& b, sample_result& r) {
  bytes_in in{b};
  std::int64_t sample = -1;
  in.pod(sample);
  if (sample < 0) return sample;
  int st = 0;
  in.pod(st);
  r.status = sample_status(st);
  in.str(r.message);
  std::uint64_t n = 0;
  in.pod(n);
  r.metrics.resize(n);
  for (double& m : r.metrics) in.pod(m);
  in.pod(r.wall_s);
  in.pod(r.particle_steps);
  in.pod(r.steps);
  in.pod(r.t_end);
  in.pod(r.early_stop);
  in.pod(r.resumed);
  in.str(r.series);
  return sample;
}

std::string host_name(int rank) {
  char b[256] = {};
  ::gethostname(b, sizeof b - 1);
  return std::string(b) + ":rank" + std::to_string(rank);
}

void master(const campaign_spec& spec, const campaign_options& opt, int ranks, campaign_summary& sum) {
  using clock = std::chrono::steady_clock;
  const auto t0 = clock::now();
  std::filesystem::create_directories(opt.out);
  detail::campaign_store store(opt.out / "campaign.sqlite", spec, opt.shard, opt.shards);
  std::vector<std::size_t> todo;  // positions in spec.expanded
  for (const campaign_sample* s : detail::samples_to_run(spec, store, opt, sum)) todo.push_back(std::size_t(s - spec.expanded.data()));
  if (opt.progress)
    std::fprintf(stderr, "campaign (MPI, %d ranks: rank 0 records, %d run samples): %zu samples (%zu done before), "
                 "%zu to run, store %s\n", ranks, ranks - 1, sum.samples, sum.skipped, todo.size(), store.file().c_str());
  std::size_t next = 0, running = 0;
  int workers = ranks - 1;  // ranks still asking
  auto last = clock::now();
  std::string buf;
  while (workers > 0) {
    int flag = 0;
    MPI_Status status;
    MPI_Iprobe(MPI_ANY_SOURCE, t_request, MPI_COMM_WORLD, &flag, &status);
    if (!flag) {
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
      if (opt.progress && std::chrono::duration<double>(clock::now() - last).count() > opt.progress_interval) {
        last = clock::now();
        const double el = std::chrono::duration<double>(last - t0).count();
        std::fprintf(stderr, "campaign: %zu/%zu done, %zu running, %zu failed or unstable, %.0f samples/h, %.3g "
                     "particle-steps/s, elapsed %.0f s\n", sum.skipped + sum.run, sum.samples, running,
                     sum.unstable + sum.failed, 3600.0 * double(sum.run) / el, sum.particle_steps / el, el);
      }
      continue;
    }
    int len = 0;
    MPI_Get_count(&status, MPI_BYTE, &len);
    buf.resize(std::size_t(len));
    MPI_Recv(buf.data(), len, MPI_BYTE, status.MPI_SOURCE, t_request, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    sample_result r;
    const std::int64_t done = unpack(buf, r);
    if (done == -2) {  // a worker whose slots are all closed
      --workers;
      continue;
    }
    if (done >= 0) {
      --running;
      const campaign_sample& s = spec.expanded[std::size_t(done)];
      if (r.status != sample_status::pending) {
        store.record(s, r, host_name(status.MPI_SOURCE));
        ++sum.run;
        sum.particle_steps += r.particle_steps;
        if (r.status == sample_status::done) ++sum.done;
        else if (r.status == sample_status::unstable) ++sum.unstable;
        else ++sum.failed;
        if (r.status != sample_status::done)
          std::fprintf(stderr, "campaign: sample %zu %s: %s\n", s.index, status_name(r.status), r.message.c_str());
      }
      continue;  // a result: no reply
    }
    const bool stop = opt.stop && opt.stop->load();
    if (next < todo.size() && !stop) {
      const std::int64_t k = std::int64_t(todo[next++]);
      store.mark_running(spec.expanded[std::size_t(k)], host_name(status.MPI_SOURCE));
      ++running;
      MPI_Send(&k, 1, MPI_INT64_T, status.MPI_SOURCE, t_work, MPI_COMM_WORLD);
    } else {
      const std::int64_t none = -1;
      MPI_Send(&none, 1, MPI_INT64_T, status.MPI_SOURCE, t_stop, MPI_COMM_WORLD);
    }
  }
  sum.wall_s = std::chrono::duration<double>(clock::now() - t0).count();
  sum.stopped = opt.stop && opt.stop->load();
}

void worker(const campaign_spec& spec, const campaign_options& opt) {
  const unsigned threads = detail::campaign_threads(opt.threads);
  std::mutex mpi;  // one send (and its reply) at a time on this rank
  const auto take = [&]() -> const campaign_sample* {
    const std::string msg = pack(-1, nullptr);
    std::int64_t k = -1;
    std::lock_guard<std::mutex> g(mpi);
    MPI_Send(msg.data(), int(msg.size()), MPI_BYTE, 0, t_request, MPI_COMM_WORLD);
    MPI_Status st;
    MPI_Recv(&k, 1, MPI_INT64_T, 0, MPI_ANY_TAG, MPI_COMM_WORLD, &st);
    return st.MPI_TAG == t_stop ? nullptr : &spec.expanded[std::size_t(k)];
  };
  const auto give = [&](const campaign_sample& s, const sample_result& r) {
    const std::string msg = pack(std::int64_t(&s - spec.expanded.data()), &r);
    std::lock_guard<std::mutex> g(mpi);
    MPI_Send(msg.data(), int(msg.size()), MPI_BYTE, 0, t_request, MPI_COMM_WORLD);
  };
  detail::run_slots(spec, opt, threads, threads, take, give);
  const std::string bye = pack(-2, nullptr);
  MPI_Send(bye.data(), int(bye.size()), MPI_BYTE, 0, t_request, MPI_COMM_WORLD);
}

}  // namespace

int run_campaign_mpi(const campaign_spec& spec, const campaign_options& opt, int argc, char** argv,
                     campaign_summary& sum) {
  int provided = 0;
  MPI_Init_thread(&argc, &argv, MPI_THREAD_SERIALIZED, &provided);
  int rank = 0, ranks = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &ranks);
  int rc = 0;
  try {
    if (provided < MPI_THREAD_SERIALIZED)
      throw std::runtime_error("campaign (MPI): this MPI gives no MPI_THREAD_SERIALIZED");
    if (ranks == 1) {
      sum = run_campaign(spec, opt);
      rc = -1;
    } else if (rank == 0) {
      master(spec, opt, ranks, sum);
      rc = -1;
    } else {
      worker(spec, opt);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "mpsquake: error (rank %d): %s\n", rank, e.what());
    MPI_Abort(MPI_COMM_WORLD, 2);
  }
  MPI_Finalize();
  return rc;
}

}  // namespace mpsquake
