#pragma once
// Juxtacrine ligand-receptor signaling (Milde et al. 2014, Sec. 4.4; Owen & Sherratt 1998).
// Per cell i: ligand a_i, free receptor f_i, bound complex b_i, in molecules; time in minutes.
// Pure functions: the rates of Eq. 18 with the feedback of Eq. 20, the homogeneous steady state,
// the RK4 advance of a tissue and the patterning intensity of Eqs. 21-22. The contact weights of Eq. 19 are in contacts.hpp.
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "sempp/integrate/rk4.hpp"
#include "sempp/signaling/contacts.hpp"

namespace sempp::signaling {

// Kinetic constants (molecules, minutes). Defaults: the reconstructed set of
// docs/model.md (shared JUXTACRINE.md), whose homogeneous steady state is (477.5, 1924.9, 198.7).
struct JuxtacrineParams {
  double ka = 3.004907577982564e-05;  // binding, per molecule per minute
  double kd = 0.12;                   // dissociation, 1/min
  double ki = 0.019;                  // internalisation, 1/min
  double da = 0.006;                  // ligand decay, 1/min
  double df = 0.03;                   // receptor decay, 1/min
  double c1 = 8.311236084549572;      // P_a amplitude, molecules/min
  double c2 = 50.0;                   // P_a half-saturation, molecules
  double m = 1.0;                     // P_a Hill exponent
  double c3 = 15.0;                   // P_f basal production, molecules/min
  double c4 = 150.75107177664842;     // P_f amplitude, molecules/min
  double c5 = 260.0;                  // P_f half-saturation, molecules
  double n = 3.0;                     // P_f Hill exponent
};

// Signaling time is in minutes (the rate constants' unit), the mechanics' in seconds: the one
// conversion between the two clocks.
inline constexpr double kSecondsPerMinute = 60.0;

// (a, f, b) of one cell, molecules.
using Species = std::array<double, 3>;
enum : std::size_t { kLigand = 0, kReceptor = 1, kComplex = 2 };

// Eq. 20 in the standard Hill form (the amplitudes C1, C4 multiply, not C1^m, C4^n: docs/model.md).
//   P_a(b) = C1 b^m / (C2^m + b^m),   P_f(b) = C3 + C4 b^n / (C5^n + b^n)
double ligand_production(double b, const JuxtacrineParams& p);
double receptor_production(double b, const JuxtacrineParams& p);

// Eq. 18, d(a, f, b)/dt (molecules/min) of a cell with species x and neighbour averages avg = <x>_i:
//   da/dt = -ka a <f> + kd <b> - da a + P_a(b)
//   df/dt = -ka <a> f + kd b  - df f + P_f(b)
//   db/dt =  ka <a> f - kd b  - ki b
Species rates(const Species& x, const Species& avg, const JuxtacrineParams& p);

// Jacobian of the homogeneous system (avg = x) at x, row-major: J[r][c] = d rate_r / d x_c.
std::array<std::array<double, 3>, 3> homogeneous_jacobian(const Species& x, const JuxtacrineParams& p);

// Steady state of the homogeneous system (avg = x) by Newton's method from `guess` (the system is
// bistable: the guess picks the branch). Throws when it does not converge.
Species homogeneous_steady_state(const Species& guess, const JuxtacrineParams& p);

// Eq. 19: <x>_i = sum_j w_ij x_j for every cell (0 for a cell without contacts).
std::vector<Species> neighbour_averages(const std::vector<Species>& x, const ContactWeights& w);

// `steps` RK4 steps of h minutes of Eqs. 18-19 for every cell (x by cell index), the weights held
// over them; a cell not `alive` keeps its species.
void advance_signals(std::vector<Species>& x, const std::vector<bool>& alive, const ContactWeights& w,
                     const JuxtacrineParams& p, double h, std::uint64_t steps, Rk4Workspace& work);

// Eqs. 21-22: I = sqrt(sum_i (b_i - bbar_i)^2), bbar_i the plain mean of b over the cells in contact
// with cell i (Eq. 22: 1/|N_i|, not the contact weights); cells without contacts do not contribute.
double patterning_intensity(const std::vector<Species>& x, const ContactWeights& w);

}  // namespace sempp::signaling
