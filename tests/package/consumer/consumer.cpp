// Uses the kernel library alone: a small periodic block, one pressure and
// one force pass, and checks that the reference state carries no force.
#include <mpsquake/kernels.hpp>
#include <mpsquake/model.hpp>

#include <cmath>
#include <cstdio>

int main() {
  using namespace mpsquake;
  lattice_spec s;
  s.D = 1;
  s.domain = polygon::rectangle(0, 0, 20, 20);
  s.materials = {material::from_engineering("m", 20, 100, 0.3)};
  s.period_x = s.period_y = 20;
  auto m = build_lattice<double>(s);
  const auto pc = m.coeffs();
  pressure_pass<double>(best_isa(), m.neighbours(), m.material_data(), m.state(), pc, m.p.data(), 0, m.stride);
  force_pass<double>(best_isa(), m.neighbours(), m.material_data(), m.state(), pc, m.p.data(), m.forces(), 0, m.stride);
  double fmax = 0;
  for (std::size_t i = 0; i < m.n; ++i) fmax = std::max(fmax, std::abs(m.fx[i]) + std::abs(m.fy[i]));
  std::printf("consumer: %zu particles, %zu bonds, kernels %s, max |f| = %g\n", m.n, m.bond_count(),
              std::string(isa_name(best_isa())).c_str(), fmax);
  return fmax == 0 ? 0 : 1;
}
