#pragma once
// Which law acts between two given elements, with what phi and cutoff: the one definition used
// by the force loop, the energy, the neighbour list and the test oracles.
#include <cmath>
#include <cstdint>

#include "sempp/core/element_store.hpp"
#include "sempp/potentials/pair_table.hpp"

namespace sempp {

struct ResolvedPair {
  const potentials::MorseLaw* law = nullptr;
  double phi = 1.0;             // pair factor phi_i phi_j (Sec. 2.2.3)
  bool depolymerizing = false;  // either member depolymerizing: F_p2 (Eq. 14)
  bool nucleus = false;         // at least one nucleus: shifted law (Eq. 15)
  potentials::NucleusShift shift{};
};

// What the choice of law needs to know about one element, wherever it is stored (the native
// element store, or per-atom arrays under LAMMPS).
struct PairMember {
  std::uint64_t cell = 0;
  int type = 0;
  ElementKind kind = ElementKind::Sce;
  double phi = 1.0;
  PhiState phi_state = PhiState::Steady;
  double radius = 0.0;  // nucleus radius (m)
};

inline ResolvedPair resolve_pair(const PairTable& pt, const PairMember& a, const PairMember& b) {
  ResolvedPair p;
  p.law = &pt.law(a.cell == b.cell, a.type, b.type);
  p.phi = a.phi * b.phi;
  const bool na = a.kind == ElementKind::Nucleus, nb = b.kind == ElementKind::Nucleus;
  p.nucleus = na || nb;
  if (p.nucleus) {
    const double radius_sum = (na ? a.radius : 0.0) + (nb ? b.radius : 0.0);
    // SCE-nucleus: n_sft = R - r_eq; nucleus-nucleus: R_a + R_b - r_eq (contact at R_a + R_b).
    const int owner = na ? a.type : b.type;
    if (a.cell == b.cell) p.law = &pt.nucleus_law(owner);
    p.shift = {radius_sum - p.law->r_eq, pt.nucleus_r_min(owner) * p.law->r_eq};
  } else {
    p.depolymerizing = a.phi_state == PhiState::Depolymerizing || b.phi_state == PhiState::Depolymerizing;
  }
  return p;
}

inline PairMember pair_member(const ElementStore& s, Slot i) {
  return {s.cell[i], s.type[i], s.kind[i], s.phi[i], s.phi_state[i], s.radius[i]};
}

inline ResolvedPair resolve_pair(const ElementStore& s, const PairTable& pt, Slot i, Slot j) {
  return resolve_pair(pt, pair_member(s, i), pair_member(s, j));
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
