#pragma once
// Cell anatomy from element positions (Milde et al. 2014, Sec. 2.2.2, 2.2.4, 4.2): membrane
// detection, neighbour densities, shape fit and polarity. Pure functions over the element store
// and the engine's neighbour lists; each costs one pass over the lists (or over the elements).
#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include "sempp/core/box.hpp"
#include "sempp/core/cell_table.hpp"
#include "sempp/core/element_store.hpp"
#include "sempp/neighbors/verlet_list.hpp"

namespace sempp::cell {

// Membrane detection (Sec. 2.2.4). 2D (Fig. 6): the same-cell neighbours within R_2d split the
// circle into angular gaps; the element is membrane when the largest gap beta_max > beta_th, and
// its outward normal is the bisector of that gap. 3D (Fig. 7): N_int same-cell and N_ext other-cell
// neighbours within R_3d; membrane when N_int < N_int^th or N_ext > N_ext^th; normal
// -sum of the unit vectors to the same-cell neighbours within R_n (>= R_3d: a wider average
// follows the cell's curvature rather than the facets of its local packing), normalised.
// A cell's own nucleus is not a boundary: a ball of radius phi (R_nuc + r_eq/4) about it counts as
// neighbours, in 2D as the angles it covers, in 3D as the bulk number density times the volume of
// the element's R_3d sphere inside that ball, credited when the element's neighbours lie on the side
// away from the nucleus (an element of the outer surface keeps its membrane flag in a thin shell).
struct MembraneParams {
  std::vector<double> radius;  // R_2d or R_3d per cell type (m); at most the list's reach
  std::vector<double> normal_radius;  // 3D: neighbours averaged for the normal, per cell type (m)
  double beta_threshold = 0.0; // rad (2D)
  int n_int_threshold = 0;     // 3D
  int n_ext_threshold = 0;     // 3D
  std::vector<double> r_eq;          // per cell type (m)
  std::vector<double> bulk_density;  // 3D: elements per m^3 in a cell's interior, per cell type
};

// Number density inside a 3D cell: fcc at the law's bulk equilibrium spacing 0.917 r_eq
// (rho = alpha = 2; docs/model.md), sqrt(2) / (0.917 r_eq)^3.
inline double bulk_density_3d(double r_eq) { return std::sqrt(2.0) / std::pow(0.917 * r_eq, 3); }

// One element's view for membrane detection: a live SCE neighbour j at offset d = y_j - y_i (m),
// r2 = |d|^2, of the element's own cell or not; and its own cell's nucleus as a ball standing in for
// neighbours, at offset d, radius phi (R_nuc + r_eq/4) (nucleus_ball_radius).
struct NeighbourOffset {
  Vec3 d;
  double r2;
  bool same_cell;
};
struct NucleusBall {
  Vec3 d;
  double radius;
};
// R_nuc is where the first layer of element centres settles about a nucleus (calibrated,
// docs/model.md: with a nucleus in place of a lattice ball's central 10 %, no element around it is
// flagged and the outer layer is complete).
inline double nucleus_ball_radius(double phi, double r_nuc, double r_eq) { return phi * (r_nuc + 0.25 * r_eq); }

struct MembraneVerdict {
  bool membrane = false;
  Vec3 normal{};  // outward unit normal (2D: of every element; 3D: of membrane elements, else 0)
};
// The neighbours an element of cell type `type` needs: those closer than this (m).
double membrane_reach(const MembraneParams& p, int type, int dim);
// Membrane detection of one SCE of cell type `type` from its neighbours closer than membrane_reach
// (in the order given: the result depends on it only through round-off) and its own cell's nuclei.
MembraneVerdict classify_membrane(int dim, int type, const std::vector<NeighbourOffset>& near,
                                  const std::vector<NucleusBall>& own_nuclei, const MembraneParams& p);

// Sets flag::kMembrane and `normal` of every live SCE (in 3D the normal of interior elements is 0);
// returns the number of membrane elements.
std::size_t detect_membrane(ElementStore& s, const neighbors::VerletList& list, const Box& box,
                            const MembraneParams& p);

// Cytoskeleton density (Sec. 4.2): d_int (same cell) and d_ext (other cells) = neighbour counts
// within R_dens (per cell type, m); d = d_int + d_ext.
void count_density(ElementStore& s, const neighbors::VerletList& list, const Box& box,
                   const std::vector<double>& radius);

// Shape of a cell: centroid, and the ellipse (2D) or ellipsoid (3D) with the same second moments as
// its elements: axes along the eigenvectors of the covariance C = <(y - c)(y - c)^T>, semi-axes
// proportional to sqrt(eigenvalues). Elongation = major / minor semi-axis = sqrt(l_max / l_min).
struct Shape {
  std::uint32_t elements = 0;  // SCEs used
  Vec3 centroid{};
  Vec3 major{};          // unit vector of the major axis (sign arbitrary), 0 for < 2 elements
  double elongation = 0;  // >= 1; 0 for < 2 elements
};

// The sums a shape is fitted from: a cell's SCE positions about its first (`ref`, images
// unwrapped about it), their sum and second moments. Partial sums of one cell (held by several MPI
// ranks) merge into the sums of all its elements, up to round-off.
struct ShapeSums {
  Vec3 ref{}, sum{};
  std::array<double, 6> second{};  // xx yy zz xy xz yz about ref (m^2)
  std::uint32_t n = 0;

  void add(const Box& box, const Vec3& y);
  void merge(const Box& box, const ShapeSums& other);
  Shape shape(const Box& box) const;
};

// One shape per cell id (SCEs only; periodic images unwrapped about each cell's first element).
std::vector<Shape> fit_shapes(const ElementStore& s, std::size_t cells, const Box& box);

// The shape of one cell's SCE positions (images unwrapped about the first), as fit_shapes.
Shape fit_shape(const std::vector<Vec3>& positions, const Box& box);

// The nucleus of a cell without one (Sec. 4.1), from its SCE positions (images unwrapped about the
// first): at the centroid c, radius R_nuc = `radius` if > 0, else f^(1/d) R + r_eq / 2 with R the
// cell radius from its radius of gyration about c (sqrt(5/3) Rg in 3D, sqrt(2) Rg in 2D); the
// round(f n) SCEs closest to c (ties in the order given, at most n - 1) make room for it.
struct NucleusPlan {
  Vec3 centre{};
  double radius = 0.0;               // m
  std::vector<std::size_t> removed;  // indices into the positions
};
NucleusPlan plan_nucleus(const std::vector<Vec3>& positions, const Box& box, double fraction, double radius,
                         double r_eq);

// The axis `axis` (sign arbitrary) oriented like `previous` (dot >= 0), so a polarity taken from a
// shape does not flip between evaluations (Fig. 4: p and p-hat); with no previous direction, the
// first non-zero component is made positive.
Vec3 orient_like(Vec3 axis, const Vec3& previous);

// Rotational diffusion of a unit polarity p: angle increments amp xi (amp = sqrt(2 D_r dt), xi
// standard normals) about z in 2D, or a kick perpendicular to p in 3D, renormalised.
Vec3 diffuse_polarity(Vec3 p, const std::array<double, 4>& xi, double amp, int dim);

// Polar distance of every live SCE (Eq. 10): p = (y - c_i) . p_i with the cell's centroid and
// polarity (cells.polarity); 0 for cells without polarity.
void set_polar_distances(ElementStore& s, const CellTable& cells, const std::vector<Shape>& shapes, const Box& box);

}  // namespace sempp::cell
