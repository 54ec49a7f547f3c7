#pragma once
// Parameter scaling of the SEM (Milde et al. 2014, Eq. 6; Sandersius & Newman 2008):
//
//   r_eq  = 2 R_cell (p_d / N)^(1/d)          p_d = pi/(2 sqrt 3) in 2D, pi/(3 sqrt 2) in 3D
//   eta   = eta_0 / N
//   kappa = kappa_0 N^(-1/3) (1 - lambda N^(-1/3))
//   u0    = kappa r_eq^2 / (8 rho^2)
//
// The paper prints the exponent 1/3 for r_eq in 2D too; 1/d is what packs N discs of diameter r_eq
// into a disc of radius R_cell (docs/model.md). The kappa scaling is the 3D one in both dimensions.
namespace sempp::potentials {

struct ScalingInput {
  int dim = 3;
  double radius = 10e-6;     // R_cell (m)
  int elements = 1000;       // N
  double stiffness = 5e-3;   // kappa_0 (N/m)
  double viscosity = 5e-3;   // eta_0 (N s/m)
  double rho = 2.0;
  double lambda = 0.75;
};

struct ScaledParams {
  double r_eq;   // m
  double eta;    // N s/m, drag per element
  double kappa;  // N/m
  double u0;     // J, intra-cell well depth
};

double packing_density(int dim);
ScaledParams scale_parameters(const ScalingInput& in);  // throws InputError on invalid input

}  // namespace sempp::potentials
