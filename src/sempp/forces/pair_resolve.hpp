#pragma once
// Which law acts between two given elements, with what phi and cutoff: the one definition used
// by the force loop, the energy, the neighbour list and the test oracles.
#include <cmath>

#include "sempp/core/element_store.hpp"
#include "sempp/forces/pair_table.hpp"

namespace sempp {

struct ResolvedPair {
  const potentials::MorseLaw* law = nullptr;
  double phi = 1.0;             // pair factor phi_i phi_j (Sec. 2.2.3)
  bool depolymerizing = false;  // either member depolymerizing: F_p2 (Eq. 14)
  bool nucleus = false;         // at least one nucleus: shifted law (Eq. 15)
  potentials::NucleusShift shift{};
};

inline ResolvedPair resolve_pair(const ElementStore& s, const PairTable& pt, Slot i, Slot j) {
  ResolvedPair p;
  p.law = &pt.law(s.cell[i] == s.cell[j], s.type[i], s.type[j]);
  p.phi = s.phi[i] * s.phi[j];
  const bool ni = s.kind[i] == ElementKind::Nucleus, nj = s.kind[j] == ElementKind::Nucleus;
  p.nucleus = ni || nj;
  if (p.nucleus) {
    const double radius_sum = (ni ? s.radius[i] : 0.0) + (nj ? s.radius[j] : 0.0);
    // SCE-nucleus: n_sft = R - r_eq; nucleus-nucleus: R_a + R_b - r_eq (contact at R_a + R_b).
    const Slot owner = ni ? i : j;
    p.shift = {radius_sum - p.law->r_eq, pt.nucleus_r_min(s.type[owner]) * p.law->r_eq};
  } else {
    p.depolymerizing = s.phi_state[i] == PhiState::Depolymerizing || s.phi_state[j] == PhiState::Depolymerizing;
  }
  return p;
}

// Interaction range of the pair (m).
inline double pair_cutoff(const ResolvedPair& p) {
  return p.nucleus ? potentials::nucleus_range(*p.law, p.shift, p.phi) : potentials::cutoff_radius(*p.law, p.phi);
}

// F/r (N/m): the force on i is (F/r) (y_i - y_j).
inline double pair_force_over_r(const ResolvedPair& p, double r2) {
  return p.nucleus ? potentials::nucleus_force_over_r(*p.law, p.shift, r2, p.phi)
                   : potentials::sem_force_over_r(*p.law, r2, p.phi, p.depolymerizing);
}

// Pair stiffness max(|dF/dr|, |F/r|) (N/m), for the stability bound.
inline double pair_stiffness(const ResolvedPair& p, double r2) {
  return p.nucleus ? potentials::nucleus_stiffness(*p.law, p.shift, r2, p.phi)
                   : potentials::sem_stiffness(*p.law, r2, p.phi, p.depolymerizing);
}

// Pair energy (J), V(r) - V(r_c).
inline double pair_energy(const ResolvedPair& p, double r2) {
  return p.nucleus ? potentials::nucleus_energy(*p.law, p.shift, std::sqrt(r2), p.phi)
                   : potentials::sem_energy(*p.law, r2, p.phi, p.depolymerizing);
}

}  // namespace sempp
