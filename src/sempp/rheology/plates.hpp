#pragma once
// The creep experiment between two plates (Milde et al. 2014, Sec. 4.1, Figs. 9-11): the pure
// pieces. After growth between two walls, the elements of the bottom layer are held fixed and
// those of the top layer form a rigid plate (flag::kPlate) that carries the load. Strain is
// (h - h0) / h0 with h the distance between the mean positions of the two layers along the axis.
#include <array>
#include <cstddef>
#include <vector>

#include "sempp/core/box.hpp"
#include "sempp/core/element_store.hpp"
#include "sempp/neighbors/verlet_list.hpp"

namespace sempp::rheology {

// How a stress sigma becomes a force on each of the n top-layer elements (docs/experiments/creep.md):
//   Plate:   sigma A / n, A the projected area of the top layer (a real plate's load);
//   Printed: sigma pi r_eq^2 (the paper's rule as printed; about ten times the authors' inputs);
//   Force:   an explicit force per element (the authors' inputs: 15169.35 fN for "15 Pa");
//   Total:   an explicit total force shared evenly, force / n (cells whose top layers hold
//            different numbers of elements carry the same load).
enum class LoadRule { Plate, Printed, Force, Total };

// Force per top-layer element (N). `force` is used by LoadRule::Force and Total only; n > 0.
double load_per_element(LoadRule rule, double sigma, double area, std::size_t n, double r_eq, double force);

// The stress a load per element implies on a plate of area A: n f / A (Pa); 0 when A = 0.
double implied_stress(double force, std::size_t n, double area);

// Area of the convex hull of points in a plane (m^2; 0 for fewer than three points or collinear
// ones), by Andrew's monotone chain.
double convex_hull_area(std::vector<std::array<double, 2>> points);

// Projected area of the elements `slots` on the plane normal to `axis` (their convex hull).
double projected_area(const ElementStore& s, const std::vector<Slot>& slots, int axis);

struct Layers {
  std::vector<ElementId> bottom, top;  // sorted
};
// The SCEs with x[axis] <= min + thickness (bottom) and >= max - thickness (top), min and max
// taken over all live SCEs.
Layers select_layers(const ElementStore& s, int axis, double thickness);

// Mean x[axis] of the live elements among `slots` (m); 0 when there are none.
double mean_coordinate(const ElementStore& s, const std::vector<Slot>& slots, int axis);

// Extent of all live elements along `axis`: max x[axis] - min x[axis] (m; 0 without elements), the
// authors' cell length L in the creep strain (L - L0) / L0.
double extent(const ElementStore& s, int axis);

// Connectivity of the SCEs, two elements linked when closer than `link` (m), over the rows of the
// neighbour list (which must be valid for the current positions and reach beyond `link`).
struct Connectivity {
  std::size_t pieces = 0;        // connected pieces of at least `min_piece` elements
  std::size_t largest = 0;       // elements in the largest piece
  std::size_t plate_links = 0;   // links between a kPlate element and one that is not
};
Connectivity connectivity(const ElementStore& s, const neighbors::VerletList& list, const Box& box, double link,
                          std::size_t min_piece);

}  // namespace sempp::rheology
