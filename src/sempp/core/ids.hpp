#pragma once
// Identifiers and per-element enumerations shared by every module.
#include <cstdint>

namespace sempp {

using ElementId = std::uint64_t;  // stable for an element's lifetime, never reused
using CellId = std::uint32_t;     // stable for a cell's lifetime, never reused
using Slot = std::uint32_t;       // position in the element store; changes when the store is sorted

inline constexpr Slot kNoSlot = ~Slot{0};
inline constexpr CellId kNoCell = ~CellId{0};

enum class ElementKind : std::uint8_t { Sce = 0, Nucleus = 1 };

// Polymerization state of an element (Sec. 2.2.3): the factor phi ramps linearly between two
// values; pairs with a depolymerizing member use F_p2 (Eq. 14), all others F_p1 (Eq. 12).
enum class PhiState : std::uint8_t { Steady = 0, Polymerizing = 1, Depolymerizing = 2 };

// Element flags (bit set).
namespace flag {
inline constexpr std::uint32_t kDead = 1u << 0;      // slot free, awaiting compaction
inline constexpr std::uint32_t kFrozen = 1u << 1;    // position held fixed by the integrator
inline constexpr std::uint32_t kMembrane = 1u << 2;  // detected membrane element
inline constexpr std::uint32_t kPlate = 1u << 3;     // member of the rigid plate (moves with its mean displacement)
// Flags that belong to a stage: cleared when a stage starts, set again by its constraints and processes.
inline constexpr std::uint32_t kStageFlags = kFrozen | kPlate;
}  // namespace flag

}  // namespace sempp
