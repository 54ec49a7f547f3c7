#include "sempp/neighbors/verlet_list.hpp"

#include <algorithm>
#include <cmath>

namespace sempp::neighbors {

double phi_cap(double phi) { return phi <= 1.0 ? 1.0 : std::ceil(phi * 16.0) / 16.0; }

namespace {
bool is_sce(const ElementStore& s, Slot i) { return s.alive(i) && s.kind[i] == ElementKind::Sce; }
bool is_nucleus(const ElementStore& s, Slot i) { return s.alive(i) && s.kind[i] == ElementKind::Nucleus; }
}  // namespace

void VerletList::build(const ElementStore& s, const PairTable& pt, const Box& box) {
  const std::size_t n = s.slots();
  build_position_ = s.position;
  cap_.resize(n);
  nuclei_ = 0;
  for (std::size_t i = 0; i < n; ++i) {
    cap_[i] = phi_cap(s.phi[i]);
    nuclei_ += is_nucleus(s, static_cast<Slot>(i)) ? 1 : 0;
  }
  build_short(s, pt, box);
  build_long(s, pt, box);
  ++builds_;
}

void VerletList::build_short(const ElementStore& s, const PairTable& pt, const Box& box) {
  const std::size_t n = s.slots();
  double cap_max = 1.0;
  for (std::size_t i = 0; i < n; ++i)
    if (is_sce(s, static_cast<Slot>(i))) cap_max = std::max(cap_max, cap_[i]);
  // Bins of half the largest list radius R; the candidates of a bin's members are the members of
  // the 5^3 bins around it, gathered once per bin with their periodic images.
  const double radius = pt.max_reach() * cap_max * cap_max + skin_;
  std::vector<Vec3> wrapped(n);
  for (std::size_t i = 0; i < n; ++i) wrapped[i] = box.wrap(build_position_[i]);
  CellGrid& grid = grid_;
  grid.build(wrapped, box, 0.5 * radius, [&](Slot i) { return is_sce(s, i); });
  off_grid_.assign(n, 0);
  off_grid_slots_.clear();
  const std::vector<Slot>& members = grid.members();

  // One pass with the stride of the last build; rows that fit are repacked to the stride this
  // build wants, a function of this build alone (so a run resumed from a checkpoint overflows its
  // rows at the same steps). Rows that overflowed are built again with that stride.
  count_.assign(n, 0);
  if (stride_ == 0) stride_ = 64;
  for (;;) {
    entries_.resize(n * stride_);
    for (std::size_t i = 0; i < n; ++i) std::fill_n(entries_.begin() + i * stride_, stride_, static_cast<Slot>(i));
    law_.assign(n * stride_, 0);
    std::uint32_t needed = 0;
#pragma omp parallel reduction(max : needed)
    {
      std::vector<double> cx, cy, cz, sx, sy, sz, r2;  // candidates of one bin and their image shifts
      std::vector<Slot> cj;
      std::vector<std::uint32_t> near;
      bool distinct_images = true;
#pragma omp for schedule(dynamic, 16)
      for (std::size_t b = 0; b < grid.bins(); ++b) {
        if (grid.first(b) == grid.first(b + 1)) continue;
        cx.clear(), cy.clear(), cz.clear(), sx.clear(), sy.clear(), sz.clear(), cj.clear();
        grid.for_each_near_bin(grid.bin_center(b), 2, [&](std::uint32_t begin, std::uint32_t end, const Vec3* image) {
          distinct_images = image != nullptr;
          const Vec3 shift = image ? *image : Vec3{};
          for (std::uint32_t m = begin; m < end; ++m) {
            const Vec3& x = wrapped[members[m]];
            cx.push_back(x.x), cy.push_back(x.y), cz.push_back(x.z);
            sx.push_back(shift.x), sy.push_back(shift.y), sz.push_back(shift.z);
            cj.push_back(members[m]);
          }
        });
        const std::size_t nc = cj.size();
        r2.resize(nc);
        near.resize(nc);
        for (std::uint32_t mi = grid.first(b); mi < grid.first(b + 1); ++mi) {
          const Slot i = members[mi];
          const Vec3 xi = wrapped[i];
          if (distinct_images) {
            // (x_i - x_j) - shift: exactly the negative of the same pair seen from j, so rows are
            // symmetric (j in row i iff i in row j) down to the last bit.
            for (std::size_t k = 0; k < nc; ++k) {  // vectorised
              const double dx = (xi.x - cx[k]) - sx[k], dy = (xi.y - cy[k]) - sy[k], dz = (xi.z - cz[k]) - sz[k];
              r2[k] = dx * dx + dy * dy + dz * dz;
            }
          } else {
            for (std::size_t k = 0; k < nc; ++k) r2[k] = norm2(box.minimum_image(xi - Vec3{cx[k], cy[k], cz[k]}));
          }
          // Within the largest radius i can have, then within each pair's own.
          const int ti = s.type[i];
          const double cap_i = cap_[i], r_i = pt.max_reach() * cap_i * cap_max + skin_;
          std::size_t hits = 0;
          for (std::size_t k = 0; k < nc; ++k) {
            near[hits] = static_cast<std::uint32_t>(k);
            hits += r2[k] < r_i * r_i ? 1 : 0;
          }
          Slot* out = entries_.data() + static_cast<std::size_t>(i) * stride_;
          std::uint8_t* out_law = law_.data() + static_cast<std::size_t>(i) * stride_;
          std::uint32_t c = 0;
          for (std::size_t h = 0; h < hits; ++h) {
            const Slot j = cj[near[h]];
            const double rl = pt.reach(ti, s.type[j]) * cap_i * cap_[j] + skin_;
            if (j == i || r2[near[h]] >= rl * rl) continue;
            if (c < stride_) {
              out[c] = j;
              out_law[c] = static_cast<std::uint8_t>(pt.law_index(s.cell[i] == s.cell[j], ti, s.type[j]));
            }
            ++c;
          }
          count_[i] = std::min(c, stride_);
          needed = std::max(needed, c);
        }
      }
    }
    // Headroom for insertions between rebuilds.
    const std::uint32_t want = (needed + needed / 4 + 8 + 15) / 16 * 16;
    if (needed <= stride_ && want != stride_) repack(want);
    if (stride_ == want) break;
    stride_ = want;
  }
}

void VerletList::repack(std::uint32_t stride) {
  const std::size_t n = count_.size();
  std::vector<Slot> entries(n * stride, 0);
  std::vector<std::uint8_t> law(n * stride, 0);
  for (std::size_t i = 0; i < n; ++i) {
    std::copy_n(entries_.begin() + i * stride_, count_[i], entries.begin() + i * stride);
    std::fill(entries.begin() + i * stride + count_[i], entries.begin() + (i + 1) * stride, static_cast<Slot>(i));
    std::copy_n(law_.begin() + i * stride_, count_[i], law.begin() + i * stride);
  }
  entries_ = std::move(entries);
  law_ = std::move(law);
  stride_ = stride;
}

double VerletList::long_radius(const ElementStore& s, const PairTable& pt, Slot a, Slot b) const {
  // A superset of the nucleus range n_sft + r_c max(1, phi) (Eq. 15) for every law the pair can use.
  const double radii = (s.kind[a] == ElementKind::Nucleus ? s.radius[a] : 0.0) +
                       (s.kind[b] == ElementKind::Nucleus ? s.radius[b] : 0.0);
  return radii + pt.reach(s.type[a], s.type[b]) * cap_[a] * cap_[b] + skin_;
}

void VerletList::build_long(const ElementStore& s, const PairTable& pt, const Box& box) {
  long_pairs_.clear();
  long_dirty_ = false;
  if (nuclei_ == 0) return;
  const std::size_t n = s.slots();
  double cap_max = 1.0, radius_max = 0.0;
  std::vector<Slot> nuclei;
  for (std::size_t i = 0; i < n; ++i) {
    if (!s.alive(static_cast<Slot>(i))) continue;
    cap_max = std::max(cap_max, cap_[i]);
    if (s.kind[i] == ElementKind::Nucleus) {
      nuclei.push_back(static_cast<Slot>(i));
      radius_max = std::max(radius_max, s.radius[i]);
    }
  }
  const double bin = pt.max_reach() * cap_max * cap_max + skin_;
  const double reach = 2.0 * radius_max + bin;
  CellGrid grid;
  grid.build(build_position_, box, bin, [&](Slot i) { return s.alive(i); });
  int bins = 1;
  for (int a = 0; a < box.dim; ++a) {  // capped at the axis's bins (every bin), NaN included
    const double want = std::ceil(reach / grid.bin_width(a));
    bins = std::max(bins, want < grid.bins_along(a) ? static_cast<int>(want) : grid.bins_along(a));
  }
  for (Slot a : nuclei) {
    const Vec3 xa = build_position_[a];
    grid.for_each_near(xa, bins, [&](Slot b) {
      if (b == a || (s.kind[b] == ElementKind::Nucleus && b < a)) return;
      const double rl = long_radius(s, pt, a, b);
      if (norm2(box.minimum_image(xa - build_position_[b])) < rl * rl) long_pairs_.emplace_back(a, b);
    });
  }
}

bool VerletList::needs_rebuild(const ElementStore& s) const {
  const std::size_t n = s.slots();
  if (build_position_.size() != n) return true;
  const double limit2 = 0.25 * skin_ * skin_;
  bool rebuild = false;
#pragma omp parallel for schedule(static) reduction(|| : rebuild)
  for (std::size_t i = 0; i < n; ++i) {
    if (!s.alive(static_cast<Slot>(i))) continue;
    rebuild = rebuild || norm2(s.position[i] - build_position_[i]) > limit2 || s.phi[i] > cap_[i];
  }
  return rebuild;
}

bool VerletList::relist_moved(const ElementStore& s, const PairTable& pt, const Box& box, std::size_t max_off_grid) {
  const std::size_t n = s.slots();
  if (build_position_.size() != n || off_grid_.size() != n) return false;
  const double limit2 = 0.25 * skin_ * skin_;
  std::vector<Slot> moved;
  std::size_t leaving = 0;
  for (Slot i = 0; i < n; ++i) {
    if (!s.alive(i)) continue;
    if (s.phi[i] > cap_[i]) return false;
    if (norm2(s.position[i] - build_position_[i]) <= limit2) continue;
    moved.push_back(i);
    leaving += is_sce(s, i) && !off_grid_[i] ? 1 : 0;
  }
  if (off_grid_slots_.size() + leaving > max_off_grid) return false;
  for (Slot k : moved) {
    build_position_[k] = s.position[k];
    if (nuclei_ > 0) long_dirty_ = true;
    if (!is_sce(s, k)) continue;  // a nucleus: long list only
    const Slot* old_row = row(k);
    for (std::uint32_t e = 0; e < count_[k]; ++e) erase(old_row[e], k);
    count_[k] = 0;
    std::fill_n(entries_.begin() + static_cast<std::size_t>(k) * stride_, stride_, k);
    if (!off_grid_[k]) off_grid_[k] = 1, off_grid_slots_.push_back(k);
    const Vec3 xk = build_position_[k];
    bool fits = true;
    auto consider = [&](Slot j) {
      if (!fits || j == k || !is_sce(s, j)) return;
      const double rl = pt.reach(s.type[k], s.type[j]) * cap_[k] * cap_[j] + skin_;
      if (norm2(box.minimum_image(xk - build_position_[j])) >= rl * rl) return;
      if (count_[k] >= stride_ || count_[j] >= stride_) {
        fits = false;
        return;
      }
      append(s, pt, k, j);
      erase(j, k);  // (listed once even where round-off made the old pair one-sided)
      append(s, pt, j, k);
    };
    grid_.for_each_near(box.wrap(xk), 2, [&](Slot j) {
      if (!off_grid_[j]) consider(j);
    });
    for (Slot j : off_grid_slots_) consider(j);
    if (!fits) return false;
  }
  if (!moved.empty()) ++relists_;
  return true;
}

void VerletList::append(const ElementStore& s, const PairTable& pt, Slot a, Slot b) {
  const std::size_t e = static_cast<std::size_t>(a) * stride_ + count_[a]++;
  entries_[e] = b;
  law_[e] = static_cast<std::uint8_t>(pt.law_index(s.cell[a] == s.cell[b], s.type[a], s.type[b]));
}

void VerletList::erase(Slot a, Slot b) {
  Slot* r = entries_.data() + static_cast<std::size_t>(a) * stride_;
  std::uint8_t* l = law_.data() + static_cast<std::size_t>(a) * stride_;
  const std::uint32_t m = count_[a];
  const std::uint32_t at = static_cast<std::uint32_t>(std::find(r, r + m, b) - r);
  if (at == m) return;
  std::copy(r + at + 1, r + m, r + at);
  std::copy(l + at + 1, l + m, l + at);
  r[m - 1] = a, l[m - 1] = 0;  // padding
  --count_[a];
}

bool VerletList::add_copy(Slot parent, Slot child, const ElementStore& s, const PairTable& pt) {
  build_position_.push_back(build_position_[parent]);
  cap_.push_back(cap_[parent]);
  count_.push_back(0);
  off_grid_.push_back(1);
  if (s.kind[child] == ElementKind::Sce) off_grid_slots_.push_back(child);
  entries_.resize(static_cast<std::size_t>(child + 1) * stride_, child);  // an empty, padded row
  law_.resize(entries_.size());
  long_dirty_ = true;
  if (s.kind[child] == ElementKind::Nucleus) {
    ++nuclei_;
    return true;
  }
  const std::uint32_t m = count_[parent];
  if (m + 1 > stride_) return false;
  const std::size_t c0 = static_cast<std::size_t>(child) * stride_, p0 = static_cast<std::size_t>(parent) * stride_;
  std::copy(entries_.begin() + p0, entries_.begin() + p0 + m, entries_.begin() + c0);
  std::copy(law_.begin() + p0, law_.begin() + p0 + m, law_.begin() + c0);
  entries_[c0 + m] = parent;
  law_[c0 + m] = static_cast<std::uint8_t>(pt.law_index(true, s.type[child], s.type[child]));
  count_[child] = m + 1;
  for (std::uint32_t k = 0; k <= m; ++k) {
    const Slot j = entries_[c0 + k];
    if (count_[j] >= stride_) return false;
    const std::size_t e = static_cast<std::size_t>(j) * stride_ + count_[j]++;
    entries_[e] = child;
    law_[e] = static_cast<std::uint8_t>(pt.law_index(s.cell[j] == s.cell[child], s.type[j], s.type[child]));
  }
  return true;
}

std::size_t VerletList::bytes() const {
  return entries_.capacity() * sizeof(Slot) + law_.capacity() + count_.capacity() * sizeof(std::uint32_t) +
         long_pairs_.capacity() * sizeof(std::pair<Slot, Slot>) + build_position_.capacity() * sizeof(Vec3) +
         cap_.capacity() * sizeof(double) + off_grid_.capacity() + off_grid_slots_.capacity() * sizeof(Slot);
}

}  // namespace sempp::neighbors
