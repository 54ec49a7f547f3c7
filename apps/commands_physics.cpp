// `sempp params` (Eq. 6 scaling) and `sempp forces` (force-law tables of Figs. 3, 5, 8).
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "commands.hpp"
#include "sempp/core/error.hpp"
#include "sempp/io/units.hpp"
#include "sempp/potentials/nucleus_pair.hpp"
#include "sempp/potentials/scaling.hpp"
#include "sempp/potentials/sem_pair.hpp"

namespace sempp::cli {

namespace {

// A number with an optional unit suffix, as in scenario files ("10um", "10 um", "5e-3 N/m"),
// converted to the SI unit `si_unit`.
CLI::Validator with_unit(const std::string& si_unit) {
  return CLI::Validator(
      [si_unit](std::string& text) {
        try {
          text = format_double(units::parse(text, si_unit));
          return std::string();
        } catch (const InputError& e) {
          return std::string(e.what());
        }
      },
      "NUMBER [" + si_unit + "]");
}

}  // namespace

void add_params_command(CLI::App& app) {
  struct Options {
    potentials::ScalingInput in;
    bool json = false;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand("params", "Model parameters r_eq, eta, kappa, u0 from Eq. 6 (SI units)");
  cmd->add_option("--dim", opt->in.dim, "Dimension, 2 or 3")->required();
  cmd->add_option("--radius", opt->in.radius, "Cell radius R_cell (m; a unit may follow: 10um)")->required()->transform(with_unit("m"));
  cmd->add_option("--elements", opt->in.elements, "Elements per cell N")->required();
  cmd->add_option("--stiffness", opt->in.stiffness, "Stiffness kappa_0 (N/m; a unit may follow)")->required()->transform(with_unit("N/m"));
  cmd->add_option("--viscosity", opt->in.viscosity, "Viscosity eta_0 (N s/m; a unit may follow)")->required()->transform(with_unit("N s/m"));
  cmd->add_option("--rho", opt->in.rho, "Scaling factor rho")->capture_default_str();
  cmd->add_option("--lambda", opt->in.lambda, "Tuning coefficient lambda")->capture_default_str();
  cmd->add_flag("--json", opt->json, "Print a JSON object with keys r_eq, eta, kappa, u0");
  cmd->callback([opt] {
    const potentials::ScaledParams p = potentials::scale_parameters(opt->in);
    if (opt->json) {
      nlohmann::json j = {{"r_eq", p.r_eq}, {"eta", p.eta}, {"kappa", p.kappa}, {"u0", p.u0}};
      std::cout << j.dump() << "\n";
    } else {
      std::cout << "r_eq  = " << format_double(p.r_eq) << " m\n"
                << "eta   = " << format_double(p.eta) << " N s/m\n"
                << "kappa = " << format_double(p.kappa) << " N/m\n"
                << "u0    = " << format_double(p.u0) << " J\n";
    }
  });
}

void add_forces_command(CLI::App& app) {
  struct Options {
    std::string law = "m";
    potentials::MorseParams p;
    double phi = 1.0;
    double r_nuc = 2.0;
    double r_min = 0.5;
    double from = 0.0;
    double to = -1.0;
    int points = 251;
    bool energy = false;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand("forces", "Tabulate a force law as CSV r,force (positive = repulsive)");
  cmd->add_option("--law", opt->law, "m (Eq. 8), p1 (Eq. 12), p2 (Eq. 14) or nucleus (Eq. 15)")
      ->check(CLI::IsMember({"m", "p1", "p2", "nucleus"}))
      ->capture_default_str();
  cmd->add_option("--alpha", opt->p.alpha, "Shifting parameter alpha")->capture_default_str();
  cmd->add_option("--rho", opt->p.rho, "Scaling factor rho")->capture_default_str();
  cmd->add_option("--u0", opt->p.u0, "Well depth u0")->capture_default_str();
  cmd->add_option("--req", opt->p.r_eq, "Equilibrium distance r_eq")->capture_default_str();
  auto* phi = cmd->add_option("--phi", opt->phi, "Polymerization factor phi >= 0 (p1, p2, nucleus)")
                  ->capture_default_str();
  cmd->add_option("--rnuc", opt->r_nuc, "Nucleus radius R_nuc (nucleus law)")->capture_default_str();
  cmd->add_option("--rmin", opt->r_min, "Saturation distance r_min, 0 < r_min < r_eq (nucleus law)")
      ->capture_default_str();
  cmd->add_option("--from", opt->from, "First r")->capture_default_str();
  cmd->add_option("--to", opt->to, "Last r (default: the law's cutoff)");
  cmd->add_option("--points", opt->points, "Number of rows")->capture_default_str();
  cmd->add_flag("--energy", opt->energy, "Add a column energy = V(r) - V(r_c)");
  cmd->callback([opt, phi] {
    const Options& o = *opt;
    const potentials::MorseLaw law = potentials::MorseLaw::from(o.p);
    require(o.phi >= 0.0, "phi", ">= 0", o.phi);
    if (o.law == "m" && phi->count() > 0) throw InputError("phi applies to the laws p1, p2 and nucleus, not m");
    require(o.points >= 2, "points", ">= 2", o.points);
    const bool nucleus = o.law == "nucleus";
    potentials::NucleusShift ns;
    if (nucleus) {
      require(o.r_nuc >= o.p.r_eq, "rnuc", ">= r_eq = " + format_double(o.p.r_eq), o.r_nuc);
      require(o.r_min > 0.0 && o.r_min < o.p.r_eq, "rmin", "in (0, r_eq) = (0, " + format_double(o.p.r_eq) + ")",
              o.r_min);
      ns = {o.r_nuc - o.p.r_eq, o.r_min};
    }
    const double phi_pair = o.law == "m" ? 1.0 : o.phi;
    const double range = nucleus ? potentials::nucleus_range(law, ns, phi_pair) : potentials::cutoff_radius(law, phi_pair);
    const double to = o.to >= 0.0 ? o.to : range;
    require(to > o.from, "to", "> from = " + format_double(o.from), to);
    require(o.from >= 0.0, "from", ">= 0", o.from);
    std::cout << (o.energy ? "r,force,energy\n" : "r,force\n");
    for (int k = 0; k < o.points; ++k) {
      const double r = o.from + (to - o.from) * k / (o.points - 1);
      const bool p2 = o.law == "p2";
      const double f = nucleus ? potentials::nucleus_force(law, ns, r, phi_pair)
                               : r * potentials::sem_force_over_r(law, r * r, phi_pair, p2);
      std::cout << format_double(r) << "," << format_double(f);
      if (o.energy)
        std::cout << "," << format_double(nucleus ? potentials::nucleus_energy(law, ns, r, phi_pair)
                                                  : potentials::sem_energy(law, r * r, phi_pair, p2));
      std::cout << "\n";
    }
  });
}

}  // namespace sempp::cli
