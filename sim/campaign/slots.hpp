// sim/campaign/slots.hpp: the samples of one process, run in one arena
// (sim/campaign/campaign_run.cpp), shared by run_campaign and the MPI workers.
#pragma once
#include <functional>
#include <vector>

#include "mpsquake/sim/campaign.hpp"

namespace mpsquake::detail {

class campaign_store;

/// The samples of `spec` in this run's shard that the store does not hold
/// finished, the costliest first, at most opt.limit; counts them in `sum`
/// (samples, skipped).
std::vector<const campaign_sample*> samples_to_run(const campaign_spec& spec, const campaign_store& store,
                                                   const campaign_options& opt, campaign_summary& sum);

/// `threads` when set, else all cores.
unsigned campaign_threads(unsigned threads);

/// Runs `slots` loops in one oneTBB arena of `threads` workers; each loop
/// takes the next sample (take(): nullptr when there is none), runs it and
/// gives its result (give). take and give are called from the slots'
/// threads, concurrently: they serialise what they share. A sample below
/// 8192 particles runs serially on its slot's thread, a larger one its
/// loops in the arena (nested, isolated). An exception from take or give
/// ends every slot and is rethrown.
void run_slots(const campaign_spec& spec, const campaign_options& opt, unsigned threads, unsigned slots,
               const std::function<const campaign_sample*()>& take,
               const std::function<void(const campaign_sample&, const sample_result&)>& give,
               std::atomic<double>* running = nullptr);

}  // namespace mpsquake::detail
