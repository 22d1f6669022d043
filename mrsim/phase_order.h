// Phase-encode order (docs/mr-sequence.md, "Phase-encode order"; paper section 3.3, approach 3):
// which of the nz k-space lines excitation e acquires.
//   random_permutation: average a = e / nz visits all nz lines once, in a fresh permutation
//                       drawn from (seed, RngStream::phaseEncodeOrder, a) (default);
//   random_uniform:     every excitation draws a line uniformly, with replacement;
//   sequential:         line e mod nz (k_z from -nz/2 to nz/2 - 1 in order).
// Stateless: line(e) depends only on (kind, nz, seed, e), never on call order or threads.
#pragma once

#include <cstdint>
#include <vector>

#include "mrsim/sequence.h"

namespace fbmr::mr {

class PhaseEncodeOrder {
 public:
  PhaseEncodeOrder(PhaseOrder kind, int lines, std::uint64_t seed) : kind_(kind), lines_(lines), seed_(seed) {}
  // Line index l in [0, nz); the phase-encode step is n = l - nz/2.
  int line(std::uint64_t excitation) const;
  // The permutation used by average a under random_permutation.
  std::vector<int> permutation(std::uint64_t average) const;

 private:
  PhaseOrder kind_;
  int lines_;
  std::uint64_t seed_;
};

}  // namespace fbmr::mr
