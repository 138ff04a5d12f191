# Kernel-level tests (label unit; each well under 20 s in Release on 2 cores):
#   simd_twins    every isa against the scalar twin, both neighbour layouts, partial ranges
#   invariants    bond antisymmetry, rigid motions, objectivity of a pre-strained body
#   patch         homogeneous strain: interior force, virial stress = plane-strain Hooke
#   conservation  momentum of a spinning body, energy drift, energy as the force potential
#   determinism   state hash across executors, threads, grains, reorder and isas
#   stability     estimate_stable_dt against the empirical limit, refusal of large steps
#   model         lattice counts, n0, Morton order, reorder, bad-input errors
#   order         rows and Morton order (and no run table) give bitwise the same state
#   damping       Rayleigh damping: twins, modal decay ratio, damped stable step
#   bond_damping  the bond form: twins, symmetric PSD, energy, uniform h, stable step, threads
#   surface       surface correction: factors, homogeneous dilatation, failure kernels with factors
foreach(_t simd_twins invariants patch conservation determinism stability model order damping
    bond_damping surface)
  mpsquake_add_test(NAME kernels_${_t} LABELS unit SOURCES test_${_t}.cpp TIMEOUT 300)
endforeach()
