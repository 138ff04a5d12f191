// sim/campaign/campaign_mpi.hpp: a campaign across MPI ranks (the program
// only, built with MPSQUAKE_MPI).
#pragma once
#include "mpsquake/sim/campaign.hpp"

namespace mpsquake {

/// Under mpirun: rank 0 holds the store and hands samples out one at a time
/// to whichever worker slot asks (each rank runs `threads` slots in its one
/// oneTBB arena, as run_campaign does); the workers send results back and
/// rank 0 records them. Returns -1 on rank 0 (which fills `sum`), 0 on the
/// workers. A single rank runs run_campaign.
int run_campaign_mpi(const campaign_spec& spec, const campaign_options& opt, int argc, char** argv,
                     campaign_summary& sum);

}  // namespace mpsquake
