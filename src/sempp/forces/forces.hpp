#pragma once
// The pair loop, written once: total force on every element from its neighbour lists, the
// walls, and the same sums for the energy. Each element writes only its own force (full short
// list); long (nucleus) pairs are evaluated in parallel and scattered in list order. The result
// is therefore bit-identical for any number of threads.
#include <cstdint>
#include <vector>

#include "sempp/core/box.hpp"
#include "sempp/core/element_store.hpp"
#include "sempp/potentials/pair_table.hpp"
#include "sempp/forces/wall.hpp"
#include "sempp/neighbors/verlet_list.hpp"

namespace sempp {

struct ForceField {
  const PairTable* pairs = nullptr;
  const std::vector<Wall>* walls = nullptr;
};

// Fast: the vectorised kernel (short_kernel.hpp); Reference: the scalar evaluators of
// sem_pair.hpp pair by pair, the oracle the fast path is tested against.
enum class ForceKernel { Fast, Reference };

struct KernelRecord;

// Buffers reused from step to step (no allocation in the step loop).
struct ForceWorkspace {
  ForceWorkspace();
  ~ForceWorkspace();
  std::vector<KernelRecord> records;  // per element, for the fast kernel
  std::vector<Vec3> pair_force;       // per long pair
  std::vector<std::uint8_t> mixed_row;  // per element: its row holds an element with phi != 1
};

// force[i] = total force on slot i (N); zero for dead slots.
void compute_forces(const ElementStore& s, const neighbors::VerletList& list, const ForceField& ff, const Box& box,
                    std::vector<Vec3>& force, ForceWorkspace& work, ForceKernel kernel = ForceKernel::Fast);
void compute_forces(const ElementStore& s, const neighbors::VerletList& list, const ForceField& ff, const Box& box,
                    std::vector<Vec3>& force, ForceKernel kernel = ForceKernel::Fast);

// Total potential energy (J): pairs V(r) - V(r_c) plus walls.
double potential_energy(const ElementStore& s, const neighbors::VerletList& list, const ForceField& ff,
                        const Box& box);

// Largest time step (s) for which a noise-free Euler step y += (dt/eta) F cannot raise the energy
// at the current configuration: dt < 2 / lambda_max of M^-1/2 H M^-1/2 (descent lemma; M = drag,
// H = Hessian), with the Gershgorin bound
//   lambda_max <= max_i [ sum_j kappa_ij (1/eta_i + 1/sqrt(eta_i eta_j)) + kappa_wall,i / eta_i ],
// kappa = max(|dF/dr|, |F/r|) of each pair. Infinite when nothing interacts.
double stable_time_step(const ElementStore& s, const neighbors::VerletList& list, const ForceField& ff,
                        const Box& box);

}  // namespace sempp
