#pragma once
// Numerical guards around a run (docs/hardening.md), as pure functions of the state:
//
//   before:  the time step of every stage that moves elements against the limits implied by its
//            pair laws and drags (forces/stability.hpp): a warning above the close-packed
//            estimate, a refusal above the isolated-pair limit; fully polymerized elements sharing
//            a position in the initial state (only noise would separate them): a warning;
//   loading: a saved state whose elements or cells are not usable (non-finite positions, unknown
//            cells or types, invalid enumerations) is rejected before it replaces anything;
//   during:  Engine::step stops on a non-finite position or a step longer than
//            system.max_step_displacement (GuardError); Simulation::run then writes a final frame.
#include <cstddef>
#include <string>
#include <utility>
#include <vector>

#include "sempp/core/box.hpp"
#include "sempp/core/cell_table.hpp"
#include "sempp/core/element_store.hpp"
#include "sempp/forces/stability.hpp"
#include "sempp/neighbors/verlet_list.hpp"

namespace sempp {

enum class StepVerdict { Ok, Warn, Refuse };

// Ok at or below limits.packed, Warn up to limits.pair, Refuse above it.
StepVerdict judge_time_step(double dt, const TimeStepLimits& limits);

// The sentence reporting a Warn or Refuse verdict for `where` (e.g. "stages.grow.dt"), with the
// numbers it rests on; type_names label the stiffest law.
std::string time_step_message(const std::string& where, double dt, const TimeStepLimits& limits,
                              const std::vector<std::string>& type_names);

// Pairs (by slot, first < second) of live, steady elements with phi >= 1 closer than `tolerance`
// (m), found through the lists (which must be current). Copies inserted at their parent's position
// ramp phi from 0 and are not steady, so growth and migration never appear here.
std::vector<std::pair<Slot, Slot>> coincident_pairs(const ElementStore& s, const neighbors::VerletList& list,
                                                    const Box& box, double tolerance);

// A copy inserted at its parent's position separates from it by the pair forces; when its phi
// ramp is shorter than a step (e.g. growth compressed into a short stage) that separation can
// take a few steps of more than the largest step allowed. An element's move is explained by an
// insertion when, before the step, it was closer than `overlap` (m) to an element whose last phi
// ramp went up from 0 and started less than its ramp duration + kInsertionSettleSteps steps ago
// (either may be the copy). Measured: such a pair is r_eq/2 apart about 5 steps after insertion.
inline constexpr double kInsertionSettleSteps = 20;

struct Move {
  Slot slot = kNoSlot;  // kNoSlot: no unexplained move longer than the limit
  double distance = 0.0;  // m
};

// The longest move of this step (positions `before` -> s.position, same slots) longer than
// `limit` that no insertion explains; ties go to the lowest slot. `list`: the step's lists; t:
// the time at the start of the step.
Move longest_unexplained_move(const ElementStore& s, const std::vector<Vec3>& before, const neighbors::VerletList& list,
                              const Box& box, double limit, double overlap, double t, double dt);

// Why a loaded store and cell table cannot be run ("" when they can): every position and numeric
// column finite, cells and types that exist, valid kinds and phi states, ids below next_id.
std::string invalid_state(const ElementStore& s, const CellTable& cells, std::size_t types);

}  // namespace sempp
