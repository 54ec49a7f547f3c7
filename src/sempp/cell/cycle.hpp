#pragma once
// The cell cycle (Milde et al. 2014, Sec. 4.3) as data: phases, what each does, how long it lasts
// and which follows, plus the pure rules of division. The process (sim/processes/cell_cycle.cpp)
// applies them.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "sempp/cell/anatomy.hpp"
#include "sempp/core/box.hpp"
#include "sempp/core/cell_table.hpp"
#include "sempp/core/ids.hpp"
#include "sempp/core/vec.hpp"
#include "sempp/integrate/rng.hpp"

namespace sempp::cell {

// What a phase does while it lasts.
//   rest:        nothing (G0)
//   grow:        duplicate elements until the SCE count has doubled (I)
//   mitosis:     dissolve the nucleus, insert a second, ramp both up; SCEs swell (M1)
//   cytokinesis: split by nearest nucleus at its start, revert the swelling (M2)
enum class PhaseAction : std::uint8_t { Rest, Grow, Mitosis, Cytokinesis };

struct CyclePhase {
  std::string name;
  PhaseAction action = PhaseAction::Rest;
  double mean = 0.0, sd = 0.0;  // duration ~ N(mean, sd^2) truncated to > 0 (s)
  int next = 0;                 // index of the phase that follows
};

struct CycleModel {
  std::vector<CyclePhase> phases;
  int start = 0;  // phase a cell is in when the cycle begins
};

// One cell's place in its cycle, kept by the executor (the native process; fix sem/cycle on the
// cell's home rank). Trivially copyable: it travels between MPI ranks.
struct CycleTimer {
  std::int32_t phase = -1;                 // index into the model's phases; -1: not begun
  std::uint32_t entries = 0;               // phases entered so far: the counter of the duration draws
  double start = 0.0, duration = 0.0;      // of the current phase (s)
  std::uint32_t insertions = 0, grown = 0; // grow: copies to make over the phase, made so far
  ElementId first_nucleus = 0, second_nucleus = 0;  // M1, M2: the spindle poles (0: no spindle); the
                                                    // second goes to the daughter
  Vec3 spindle_axis{};                     // drawn at M1: the poles' axis while they coincide
  double born = 0.0;                       // start of the division that made the cell (founders: cycle start)
  std::uint32_t generation = 0;
};

// An event due at time t_event happens at the first step whose time t has t >= t_event - 1e-9 s.
inline bool due(double t_event, double t) { return t >= t_event - 1e-9; }

// Growth (I): n copies, one every T_I / n from the phase start (s between copies).
double copy_interval(const CycleTimer& tr);
// Time of the next growth copy (s); infinity outside grow or once all n are made.
double next_copy(const CycleModel& m, const CycleTimer& tr);
// Time the current phase ends (s).
inline double phase_end(const CycleTimer& tr) { return tr.start + tr.duration; }

// Phase entry at time t: the timer moves to the phase after its own (the model's start when not
// begun), with a duration drawn from the key (seed, CellCycle, entries, cell). Returns the new
// phase's action, for the executor to carry out (growth: start_growth; mitosis: the second nucleus
// and spindle_axis; cytokinesis: split_mother and divide). Leaving cytokinesis releases the
// spindle: its poles are returned in `released` (0 when none) and cleared from the timer.
struct PhaseEntry {
  PhaseAction action;
  std::array<ElementId, 2> released{};
};
PhaseEntry enter_next_phase(const CycleModel& m, CycleTimer& tr, double t, std::uint64_t seed, std::uint64_t cell);

// Growth (I) begins with `sces` SCEs: to double them (to_type false, the paper), or up to twice
// `type_reference`, the SCEs its type's cells began the cycle with (to_type, size regulation).
void start_growth(CycleTimer& tr, std::uint32_t sces, std::uint32_t type_reference, bool to_type);

// M1: the spindle starts along the cell's long axis when its elongation exceeds 1.05 (Hertwig's
// rule: the shape carries the constraints of the surrounding tissue), else along a random unit
// vector (z = 0 in 2D) keyed by (seed, CellCycle, entries, cell) at a sub-counter no duration
// redraw reaches.
Vec3 spindle_axis(const Shape& shape, int dim, std::uint64_t seed, const CycleTimer& tr, std::uint64_t cell);

// M2: SCEs of the swollen mother are linked within 1.5 r_eq times its pair factor phi_s^2 (m).
inline double division_link(double swelling, double r_eq) { return 1.5 * swelling * swelling * r_eq; }

// M2 at time t: the mother's division count and birth time move on; returns the daughter's timer
// (the same phase and clock, its own duration draws keyed by its own id, no spindle to drive: the
// mother drives it until cytokinesis ends).
CycleTimer divide(CycleTimer& mother, double t);

// M1 and M2 with both poles: the spindle drives the nuclei (spindle_forces); otherwise the nucleus
// is centred (centering_force).
bool spindle_drives(const CycleModel& m, const CycleTimer& tr);

// The nuclei's drive is refreshed every 0.05 s (s); it holds between refreshes.
inline constexpr double kDriveInterval = 0.05;

// Checks the model: names unique, every `next` valid, a mitosis phase followed by a cytokinesis
// phase and every cytokinesis phase preceded by a mitosis one, durations mean > 0, sd >= 0.
// Throws InputError naming `where` (the scenario table) and the offending entry.
void validate(const CycleModel& m, const std::string& where);

// A phase duration: mean + sd g with g standard normal, redrawn (sub-counter 1, 2, ...) until
// positive. Keyed by the caller (seed, stream, cell, phase entry), so reproducible anywhere.
double draw_duration(const CyclePhase& p, const rng::Key& key);

// Division (M2): for each SCE position, 1 when it is nearer to nucleus b than to nucleus a
// (distances as given: minimum-image vectors to a and to b), else 0.
std::vector<std::uint8_t> nearer_to_b(const std::vector<Vec3>& to_a, const std::vector<Vec3>& to_b);

// Division (M2) along the cell: each SCE goes to the nucleus it is nearer to along paths through
// the mother's SCEs (steps between SCEs within `link`; a path from nucleus x starts at the SCE
// nearest x, at its straight distance): 1 for b, 0 for a. With g = d_a - d_b, both sides
// {g > t} and {g <= t} are connected for any t (an SCE's predecessor towards b has g at least as
// large). t = 0 unless one side would hold fewer than ceil(min_fraction n) of the n SCEs; then
// that side gets exactly that many, those of largest g for b (smallest for a), ties to the shorter
// path from its nucleus (so it stays connected; the other side may then have pieces at the tie,
// which join_fragments gives back). A piece of the mother no path reaches goes whole
// to the nucleus nearer its centroid; the balancing counts those on the small side.
// min_fraction in [0, 0.5]. Positions: minimum-image vectors to a and to b.
std::vector<std::uint8_t> split_along_cell(const std::vector<Vec3>& to_a, const std::vector<Vec3>& to_b, double link,
                                           double min_fraction);

// The split of a dividing mother's SCEs: by nearer nucleus (the paper) with join_fragments, unless
// a side then holds fewer than ceil(min_fraction n); then split_along_cell with join_fragments, or
// the first if that left its smaller side larger.
std::vector<std::uint8_t> split_mother(const std::vector<Vec3>& to_a, const std::vector<Vec3>& to_b, double link,
                                       double min_fraction);

// Makes both sides of a split connected where it can: a piece of a side (elements linked within
// `link`) that is not the side's main piece and touches the other side joins it, the smallest piece
// first, until none is left. A side's main piece is the one holding its anchor (keep[side], the
// SCE nearest that side's nucleus, when it is on that side), else its largest. Positions relative
// to any common point.
void join_fragments(const std::vector<Vec3>& position, std::vector<std::uint8_t>& side, double link,
                    std::array<std::size_t, 2> keep = {SIZE_MAX, SIZE_MAX});

// The nuclei's drive (docs/model.md):
//  - M1 and M2: the two nuclei a, b are the poles of the mitotic spindle, held at y_c -+ (L/2) u
//    about the body's SCE centroid y_c, L = R_a + R_b, u the unit vector a -> b (`axis` while the
//    poles coincide, |ab| <= 1e-3 R_a): F_k = f_s (u0/r_eq) phi_b (target_k - y_k) / L;
//  - other phases: F = f_c (u0/r_eq) (y_c - y_n) / R_n holds the nucleus at the centroid.
// Differences are minimum images in `box`.
struct Pole {
  Vec3 position;
  double radius, phi;
};
std::array<Vec3, 2> spindle_forces(const Box& box, const Vec3& centroid, const Pole& a, const Pole& b, const Vec3& axis,
                                   double f_s, double u0, double r_eq);
Vec3 centering_force(const Box& box, const Vec3& centroid, const Vec3& nucleus, double nucleus_radius, double f_c,
                     double u0, double r_eq);

// What a daughter inherits from its mother at cytokinesis, declared in one place:
//   type       the mother's (the daughter is the same kind of cell)
//   polarity   the mother's vector (its sign is refreshed by the polarity process)
//   elongation 0 (unknown until the shape is fitted again)
//   phase      the mother's (both are in cytokinesis; the cycle process then draws fresh timers
//              for each, keyed by its own id: the daughters' cycles are independent)
//   signal     the mother's juxtacrine a, f, b (molecules per cell: each daughter presents the
//              mother's levels on its share of the membrane and regrows from there)
//   elements   0: the split moves them (Engine::move_to_cell)
Cell daughter_of(const Cell& mother);

}  // namespace sempp::cell
