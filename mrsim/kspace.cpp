#include "mrsim/kspace.h"

namespace fbmr::mr {

KSpace::KSpace(int nx_, int nz_, double flowGradient_T_m_)
    : nx(nx_),
      nz(nz_),
      flowGradient_T_m{-flowGradient_T_m_, 0.0, flowGradient_T_m_},
      re(static_cast<std::size_t>(c_flowCount) * nx_ * nz_, 0.0),
      im(re.size(), 0.0),
      visits(static_cast<std::size_t>(nz_), 0) {}

}  // namespace fbmr::mr
