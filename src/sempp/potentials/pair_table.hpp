#pragma once
// Pair-class table: which law acts between two elements.
//
// Elements of the same cell interact through their type's intra-cell law; elements of different
// cells through the inter-cell law of their (type, type) pair. Inter-cell laws between different
// types default to the mixing rule
//     u0 = sqrt(u0_a u0_b),  r_eq = (r_eq_a + r_eq_b)/2,  rho, alpha, cutoff: arithmetic means,
// applied to the two types' own inter-cell laws; an explicit heterotypic law replaces it.
// Nucleus pairs use the same class of law (intra or inter), shifted as in Eq. 15.
#include <cstdint>
#include <map>
#include <utility>
#include <vector>

#include "sempp/potentials/nucleus_pair.hpp"
#include "sempp/potentials/sem_pair.hpp"

namespace sempp {

struct TypeLaws {
  potentials::MorseParams intra;  // same cell
  potentials::MorseParams inter;  // other cells of the same type
  double nucleus_r_min = 0.5;     // r_min / r_eq of the nucleus law (Eq. 15), in (0, 1)
  double nucleus_strength = 1.0;  // u0 of the nucleus law within the cell / the intra law's u0, > 0
};

class PairTable {
 public:
  PairTable() = default;
  // Throws InputError for invalid parameters. Heterotypic keys are (a, b) with a < b.
  explicit PairTable(const std::vector<TypeLaws>& types,
                     const std::map<std::pair<int, int>, potentials::MorseParams>& heterotypic = {});

  int types() const { return ntypes_; }

  // Index of the law between two elements: intra t for the same cell, n + a n + b otherwise.
  int law_index(bool same_cell, int ta, int tb) const { return same_cell ? ta : ntypes_ + ta * ntypes_ + tb; }
  const potentials::MorseLaw& law(bool same_cell, int ta, int tb) const { return laws_[law_index(same_cell, ta, tb)]; }
  const potentials::MorseLaw& law(int index) const { return laws_[index]; }
  int laws() const { return static_cast<int>(laws_.size()); }

  // Law indices are stored per neighbour-list entry in one byte: n + n^2 <= 255.
  static constexpr int kMaxTypes = 15;
  const potentials::MorseLaw& intra(int t) const { return laws_[t]; }
  const potentials::MorseLaw& inter(int ta, int tb) const { return laws_[ntypes_ + ta * ntypes_ + tb]; }

  // Largest cutoff (at phi <= 1) of any law that can act between types ta and tb (m).
  double reach(int ta, int tb) const { return reach_[ta * ntypes_ + tb]; }
  double max_reach() const { return max_reach_; }

  // r_min / r_eq of the nucleus law of a type (Eq. 15).
  double nucleus_r_min(int t) const { return r_min_[t]; }
  // The law a nucleus of type t follows with the elements of its own cell (Eq. 15): the intra law
  // with u0 times nucleus_strength.
  const potentials::MorseLaw& nucleus_law(int t) const { return nucleus_laws_[t]; }

 private:
  int ntypes_ = 0;
  std::vector<potentials::MorseLaw> laws_;
  std::vector<double> reach_;
  std::vector<double> r_min_;
  std::vector<potentials::MorseLaw> nucleus_laws_;
  double max_reach_ = 0.0;
};

// The default mixing rule for inter-cell laws between two types.
potentials::MorseParams mix_inter(const potentials::MorseParams& a, const potentials::MorseParams& b);

}  // namespace sempp
