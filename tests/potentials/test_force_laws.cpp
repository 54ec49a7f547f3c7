// Force laws (Eqs. 8-9, 12-16): against the high-precision reference tables of
// tools/reference_forces.py, F = -dV/dr by finite differences, F(r_eq) = 0, cutoffs, Newton's
// third law through the pair loop.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "sempp/potentials/nucleus_pair.hpp"
#include "sempp/potentials/scaling.hpp"
#include "sempp/potentials/sem_pair.hpp"
#include "sempp/potentials/wall_lj93.hpp"

using namespace sempp::potentials;

namespace {

std::vector<std::vector<std::string>> read_csv(const std::string& path) {
  std::ifstream in(path);
  EXPECT_TRUE(in) << path;
  std::vector<std::vector<std::string>> rows;
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    std::vector<std::string> row;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) row.push_back(cell);
    rows.push_back(row);
  }
  return rows;
}

// Parses a table value; values below the double range (exp(-1800)) read as 0.
double num(const std::string& text) { return std::strtod(text.c_str(), nullptr); }

// |a - b| <= tol (|b| + scale): relative where the value is large, absolute near zero crossings
// (and in the subnormal range).
void expect_close(double a, double b, double scale, double tol, const std::string& what) {
  EXPECT_LE(std::abs(a - b), tol * (std::abs(b) + scale) + 1e-300) << what << ": got " << a << ", reference " << b;
}

}  // namespace

TEST(ForceLaws, MatchHighPrecisionReference) {
  const auto rows = read_csv(SEMPP_TEST_DATA "/reference_forces.csv");
  ASSERT_GT(rows.size(), 1000u);
  for (const auto& c : rows) {
    const std::string law_name = c[0];
    MorseParams p{num(c[3]), num(c[4]), num(c[2]), num(c[1])};
    const MorseLaw law = MorseLaw::from(p);
    const double phi = num(c[5]), r = num(c[8]);
    const double f_ref = num(c[9]), e_ref = num(c[10]);
    double f, e;
    if (law_name == "nucleus") {
      const NucleusShift ns{num(c[6]) - p.r_eq, num(c[7])};
      f = nucleus_force(law, ns, r, phi);
      e = nucleus_energy(law, ns, r, phi);
    } else {
      const bool depol = law_name == "p2";
      f = r * sem_force_over_r(law, r * r, phi, depol);
      e = sem_energy(law, r * r, phi, depol);
    }
    // Near a zero crossing the law is a difference of two terms: allow round-off relative to
    // their size, |F| <= 2 s rho u0 r / r_eq^2 (2 E^2 + a E) (and u0 phi^2/s (E^2 + a E) for V).
    const double n = law_name == "nucleus" ? std::max(r - (num(c[6]) - p.r_eq), num(c[7])) : r;
    const double e_n = morse_e(law, n * n, phi);
    const double a = shape_factor(law, phi, law_name == "p2");
    const double f_terms = law.force_pref * n * e_n * (2 * e_n + std::abs(a));
    const double v_terms = law.energy_pref * phi * phi * (1 + std::abs(a)) * std::max(e_n, 1.0);
    const std::string where = law_name + " alpha=" + c[1] + " rho=" + c[2] + " phi=" + c[5] + " r=" + c[8];
    expect_close(f, f_ref, 10 * f_terms, 1e-13, "force " + where);
    expect_close(e, e_ref, 10 * v_terms, 1e-13, "energy " + where);
  }
}

TEST(ForceLaws, WallMatchesHighPrecisionReference) {
  const auto rows = read_csv(SEMPP_TEST_DATA "/reference_walls.csv");
  ASSERT_GT(rows.size(), 200u);
  for (const auto& c : rows) {
    const WallLaw w{c[0] == "paper" ? Lj93Form::Paper : Lj93Form::Lammps, num(c[1]), num(c[2]),
                    num(c[3])};
    const double r = num(c[4]);
    expect_close(wall_force(w, r), num(c[5]), 1e-12 * w.epsilon / w.sigma, 1e-12, "wall force " + c[0] + " r=" + c[4]);
    expect_close(wall_energy(w, r), num(c[6]), 1e-12 * w.epsilon, 1e-12, "wall energy " + c[0] + " r=" + c[4]);
  }
}

TEST(ForceLaws, ForceVanishesAtEquilibriumForEveryAlpha) {
  for (double rho : {1.2, 2.0, 3.0, 5.0}) {
    for (double alpha = 1.0; alpha <= 6.0 + 1e-9; alpha += 0.25) {
      const MorseLaw law = MorseLaw::from({1.0, 1.0, rho, alpha});
      const double f_eq = sem_force_over_r(law, 1.0, 1.0, false);
      const double f_scale = std::abs(sem_force_over_r(law, 0.25, 1.0, false)) * 0.5;
      EXPECT_LE(std::abs(f_eq), 1e-13 * f_scale) << "rho=" << rho << " alpha=" << alpha;
      // Repulsive inside, attractive just outside.
      EXPECT_GT(sem_force_over_r(law, 0.9 * 0.9, 1.0, false), 0.0);
      EXPECT_LT(sem_force_over_r(law, 1.1 * 1.1, 1.0, false), 0.0);
    }
  }
}

TEST(ForceLaws, PolymerizationMovesTheZeroToPhiReq) {
  const MorseLaw law = MorseLaw::from({2.0, 1.5, 2.0, 2.0});
  for (double phi : {0.2, 0.5, 0.8, 1.0, 1.2}) {
    const double r = phi * 1.5;
    EXPECT_NEAR(sem_force_over_r(law, r * r, phi, false), 0.0, 1e-13) << phi;
  }
  // phi = 0: no force and no energy at any distance, r = 0 included.
  for (double r : {0.0, 0.3, 1.0, 2.0}) {
    EXPECT_EQ(sem_force_over_r(law, r * r, 0.0, false), 0.0);
    EXPECT_EQ(sem_force_over_r(law, r * r, 0.0, true), 0.0);
    EXPECT_EQ(sem_energy(law, r * r, 0.0, true), 0.0);
  }
  // F_p2 adds adhesion: below F_p1 wherever E > 0, equal at phi = 1.
  for (double r : {0.5, 1.0, 1.5, 2.0}) {
    EXPECT_LT(sem_force_over_r(law, r * r, 0.5, true), sem_force_over_r(law, r * r, 0.5, false));
    EXPECT_EQ(sem_force_over_r(law, r * r, 1.0, true), sem_force_over_r(law, r * r, 1.0, false));
  }
}

TEST(ForceLaws, ForceOverRIsFiniteAtZeroDistance) {
  const MorseLaw law = MorseLaw::from({1.0, 1.0, 2.0, 3.0});
  EXPECT_TRUE(std::isfinite(sem_force_over_r(law, 0.0, 1.0, false)));
  EXPECT_TRUE(std::isfinite(sem_force_over_r(law, 0.0, 0.3, true)));
  const NucleusShift ns{1.5, 0.5};
  const double fr = nucleus_force_over_r(law, ns, 0.0, 1.0);
  EXPECT_TRUE(std::isfinite(fr));
  EXPECT_EQ(fr * 0.0, 0.0);  // the force vector (F/r) d at d = 0
}

TEST(ForceLaws, ZeroBeyondCutoff) {
  for (double alpha : {1.0, 2.0, 6.0}) {
    const MorseLaw law = MorseLaw::from({1.0, 1.3, 2.0, alpha});
    for (double phi : {0.5, 1.0, 1.1, 1.5}) {
      const double rc = 2.5 * 1.3 * std::max(1.0, phi);
      for (double r : {rc, rc * (1 + 1e-12), rc * 1.01, rc * 2.0, rc * 10.0}) {
        EXPECT_EQ(sem_force_over_r(law, r * r, phi, false), 0.0) << r;
        EXPECT_EQ(sem_force_over_r(law, r * r, phi, true), 0.0) << r;
        EXPECT_EQ(sem_energy(law, r * r, phi, false), 0.0) << r;
      }
      const double inside = rc * (1 - 1e-9);
      EXPECT_NE(sem_force_over_r(law, inside * inside, phi, false), 0.0) << "phi=" << phi;
    }
    const NucleusShift ns{2.0, 0.5 * 1.3};
    const double range = nucleus_range(law, ns, 1.0);
    EXPECT_DOUBLE_EQ(range, 2.0 + 2.5 * 1.3);
    EXPECT_EQ(nucleus_force(law, ns, range, 1.0), 0.0);
    EXPECT_NE(nucleus_force(law, ns, range * (1 - 1e-9), 1.0), 0.0);
  }
  const WallLaw w{Lj93Form::Lammps, 1.0, 1.0, 2.5};
  EXPECT_EQ(wall_force(w, 2.5), 0.0);
  EXPECT_EQ(wall_energy(w, 3.0), 0.0);
}

TEST(ForceLaws, ForceIsMinusEnergyGradient) {
  // Central differences of the C++ energies, away from the cutoff and the saturation kink.
  auto check = [](auto energy, auto force, double r, const std::string& what) {
    const double h = 1e-6 * std::max(1.0, r);
    const double fd = -(energy(r + h) - energy(r - h)) / (2 * h);
    const double f = force(r);
    EXPECT_NEAR(fd, f, 1e-6 * (std::abs(f) + 1.0)) << what << " r=" << r;
  };
  for (double alpha : {1.0, 2.0, 4.0, 6.0})
    for (double phi : {0.3, 0.8, 1.0, 1.2})
      for (bool depol : {false, true}) {
        const MorseLaw law = MorseLaw::from({0.8, 1.1, 2.0, alpha});
        const double rc = cutoff_radius(law, phi);
        for (double r = 0.05; r < rc - 0.01; r += 0.07)
          check([&](double x) { return sem_energy(law, x * x, phi, depol); },
                [&](double x) { return x * sem_force_over_r(law, x * x, phi, depol); }, r,
                "alpha=" + std::to_string(alpha) + " phi=" + std::to_string(phi) + (depol ? " p2" : " p1"));
      }
  const MorseLaw law = MorseLaw::from({1.0, 1.0, 2.0, 2.0});
  const NucleusShift ns{1.7, 0.4};
  for (double r = 0.05; r < nucleus_range(law, ns, 0.9) - 0.01; r += 0.05) {
    if (std::abs(r - (ns.shift + ns.r_min)) < 0.01) continue;
    check([&](double x) { return nucleus_energy(law, ns, x, 0.9); },
          [&](double x) { return nucleus_force(law, ns, x, 0.9); }, r, "nucleus");
  }
  for (auto form : {Lj93Form::Paper, Lj93Form::Lammps}) {
    const WallLaw w{form, 0.3, 0.6, 1.5};
    for (double r = 0.15; r < 1.49; r += 0.03) {
      if (std::abs(r - w.r_floor()) < 0.01) continue;
      check([&](double x) { return wall_energy(w, x); }, [&](double x) { return wall_force(w, x); }, r, "wall");
    }
  }
}

TEST(ForceLaws, StiffnessIsTheForceSlopeOrTransverseTerm) {
  // max(|dF/dr|, |F/r|) with dF/dr checked by central differences of the force.
  for (double alpha : {1.0, 2.0, 5.0})
    for (double phi : {0.4, 1.0, 1.3})
      for (bool depol : {false, true}) {
        const MorseLaw law = MorseLaw::from({1.0, 1.0, 2.0, alpha});
        for (double r = 0.05; r < cutoff_radius(law, phi) - 0.01; r += 0.09) {
          const double h = 1e-6;
          auto F = [&](double x) { return x * sem_force_over_r(law, x * x, phi, depol); };
          const double slope = (F(r + h) - F(r - h)) / (2 * h);
          EXPECT_NEAR(sem_force_slope_uncut(law, r * r, phi, depol), slope, 1e-6 * (std::abs(slope) + 1)) << r;
          EXPECT_DOUBLE_EQ(sem_stiffness(law, r * r, phi, depol),
                           std::max(std::abs(sem_force_slope_uncut(law, r * r, phi, depol)), std::abs(F(r) / r)));
        }
      }
  const WallLaw w{Lj93Form::Paper, 0.5, 0.7, 2.0};
  for (double r = 0.2; r < 1.9; r += 0.1) {
    const double h = 1e-7;
    const double slope = (wall_force(w, r + h) - wall_force(w, r - h)) / (2 * h);
    EXPECT_NEAR(wall_stiffness(w, r), std::abs(slope), 1e-5 * (std::abs(slope) + 1)) << r;
  }
}

TEST(ForceLaws, WallWellDepths) {
  // Paper form: depth 2 eps at 3^(1/6) sigma; LAMMPS form: minimum at (2/5)^(1/6) sigma.
  const WallLaw paper{Lj93Form::Paper, 1.0, 1.0, 1e9};
  const WallLaw lammps{Lj93Form::Lammps, 1.0, 1.0, 1e9};
  EXPECT_NEAR(wall_energy(paper, std::pow(3.0, 1.0 / 6.0)), -2.0, 1e-12);
  EXPECT_NEAR(wall_force(paper, std::pow(3.0, 1.0 / 6.0)), 0.0, 1e-12);
  EXPECT_NEAR(wall_force(lammps, std::pow(0.4, 1.0 / 6.0)), 0.0, 1e-12);
}

TEST(ForceLaws, InvalidParametersNameTheParameter) {
  auto message = [](MorseParams p) {
    try {
      MorseLaw::from(p);
    } catch (const std::exception& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message({1, 1, 2, 0}).find("alpha must be in (0, 2 e^rho)"), std::string::npos);
  EXPECT_NE(message({1, 1, 2, 2 * std::exp(2.0)}).find("alpha"), std::string::npos);
  EXPECT_NE(message({1, 1, 0, 2}).find("rho must be > 0"), std::string::npos);
  EXPECT_NE(message({1, -1, 2, 2}).find("r_eq must be > 0"), std::string::npos);
  EXPECT_NE(message({-1, 1, 2, 2}).find("u0 must be >= 0"), std::string::npos);
  EXPECT_EQ(message({1, 1, 2, 14.7}), "no error");  // just below 2 e^2
}

TEST(Scaling, AuthorsInputValues) {
  // R_cell = 10 um, N = 1000, kappa_0 = 5e-3 N/m, eta_0 = 5e-3 N s/m, rho = 2, lambda = 0.75 (3D):
  // r_eq = 1.8094 um, u0 = 4.73e-17 J, eta = 5e-6 N s/m (docs: authors' input files).
  const ScaledParams p = scale_parameters({3, 10e-6, 1000, 5e-3, 5e-3, 2.0, 0.75});
  EXPECT_NEAR(p.r_eq, 1.8094e-6, 1e-10);
  EXPECT_NEAR(p.u0, 4.73e-17, 0.005e-17);
  EXPECT_DOUBLE_EQ(p.eta, 5e-6);
  EXPECT_DOUBLE_EQ(p.kappa, 5e-3 * 0.1 * (1 - 0.075));
  // 2D: r_eq = 2 R sqrt(p_d / N) with p_d = pi / (2 sqrt 3).
  const ScaledParams q = scale_parameters({2, 10e-6, 100, 5e-3, 5e-3, 2.0, 0.75});
  EXPECT_NEAR(q.r_eq, 2 * 10e-6 * std::sqrt(M_PI / (2 * std::sqrt(3.0)) / 100), 1e-18);
}

TEST(Scaling, InvalidInputNamesTheParameter) {
  auto message = [](ScalingInput in) {
    try {
      scale_parameters(in);
    } catch (const std::exception& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(message({3, 10e-6, 0, 5e-3, 5e-3}), "elements must be >= 1 (got 0)");
  EXPECT_EQ(message({3, -1.0, 10, 5e-3, 5e-3}), "radius must be > 0 m (got -1)");
  EXPECT_EQ(message({3, 1e-5, 10, -5e-3, 5e-3}), "stiffness must be > 0 N/m (got -0.005)");
  EXPECT_EQ(message({3, 1e-5, 10, 5e-3, 0.0}), "viscosity must be > 0 N s/m (got 0)");
  EXPECT_EQ(message({3, 1e-5, 10, 5e-3, 5e-3, 0.0}), "rho must be > 0 (got 0)");
  EXPECT_EQ(message({4, 1e-5, 10, 5e-3, 5e-3}), "dimension must be 2 or 3 (got 4)");
}
