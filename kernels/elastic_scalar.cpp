// kernels/elastic_scalar.cpp: the scalar reference twins of the elastic
// kernels: elastic_body.hpp over one lane (scalar_pack). The SIMD kernels
// (elastic_<isa>.cpp) are the same source over a batch, so they reproduce
// these results bit for bit. Read elastic_body.hpp and pair_terms.hpp first:
// they are the specification in code.
#include "lane_pack.hpp"
#include "elastic_body.hpp"

namespace mpsquake::detail {

template <class Real>
kernel_table<Real> scalar_table() {
  return elastic_body<Real, scalar_pack<Real>>::table();
}
template kernel_table<float> scalar_table<float>();
template kernel_table<double> scalar_table<double>();

}  // namespace mpsquake::detail
