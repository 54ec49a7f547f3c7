#include "sempp/cell/cycle.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <numeric>

#include "sempp/core/error.hpp"

namespace sempp::cell {

void validate(const CycleModel& m, const std::string& where) {
  const int n = static_cast<int>(m.phases.size());
  if (n == 0) throw InputError(where + ".phases: at least one phase");
  std::map<std::string, int> seen;
  for (int k = 0; k < n; ++k) {
    const CyclePhase& p = m.phases[k];
    const std::string at = where + ": phase \"" + p.name + "\"";
    if (!seen.emplace(p.name, k).second) throw InputError(at + " is listed twice");
    if (!(p.mean > 0.0)) throw InputError(at + ": mean duration must be > 0 s, got " + format_double(p.mean));
    if (!(p.sd >= 0.0)) throw InputError(at + ": standard deviation must be >= 0 s, got " + format_double(p.sd));
    if (p.next < 0 || p.next >= n) throw InputError(at + ": its next phase is not in the cycle");
    const CyclePhase& next = m.phases[p.next];
    if (p.action == PhaseAction::Mitosis && next.action != PhaseAction::Cytokinesis)
      throw InputError(at + " (mitosis) must be followed by a cytokinesis phase, not \"" + next.name + "\"");
    if (next.action == PhaseAction::Cytokinesis && p.action != PhaseAction::Mitosis)
      throw InputError(where + ": phase \"" + next.name + "\" (cytokinesis) must follow a mitosis phase, not \"" +
                       p.name + "\"");
  }
  if (m.start < 0 || m.start >= n) throw InputError(where + ".start: not a phase of the cycle");
  if (m.phases[m.start].action == PhaseAction::Cytokinesis)
    throw InputError(where + ".start: a cycle cannot start in cytokinesis (it needs two nuclei)");
}

double draw_duration(const CyclePhase& p, const rng::Key& key) {
  if (p.sd == 0.0) return p.mean;
  for (std::uint64_t sub = 0;; ++sub) {
    const double g = rng::normals(key, sub)[0];
    const double d = p.mean + p.sd * g;
    if (d > 0.0) return d;
  }
}

std::vector<std::uint8_t> nearer_to_b(const std::vector<Vec3>& to_a, const std::vector<Vec3>& to_b) {
  std::vector<std::uint8_t> out(to_a.size());
  for (std::size_t k = 0; k < to_a.size(); ++k) out[k] = norm2(to_b[k]) < norm2(to_a[k]) ? 1 : 0;
  return out;
}

namespace {
// The SCE nearest the point the vectors `to` are measured from (the first of equals).
std::size_t nearest_to(const std::vector<Vec3>& to) {
  std::size_t best = 0;
  for (std::size_t k = 1; k < to.size(); ++k)
    if (norm2(to[k]) < norm2(to[best])) best = k;
  return best;
}

// Pieces of n elements joined where linked(a, b) (union-find over all pairs): label[k] is the
// representative of k's piece.
template <class Linked>
std::vector<std::size_t> piece_labels(std::size_t n, Linked linked) {
  std::vector<std::size_t> root(n);
  std::iota(root.begin(), root.end(), 0);
  auto find = [&](std::size_t a) {
    while (root[a] != a) a = root[a] = root[root[a]];
    return a;
  };
  for (std::size_t a = 0; a < n; ++a)
    for (std::size_t b = a + 1; b < n; ++b)
      if (linked(a, b)) root[find(a)] = find(b);
  for (std::size_t a = 0; a < n; ++a) root[a] = find(a);
  return root;
}

// Shortest path lengths from a nucleus at -to[k] relative to SCE k, through the SCE nearest it and
// then links shorter than `link` (Dijkstra on the dense link graph; n is one cell's SCEs). One
// root, so that the SCEs on a shortest path all lie on its side. Infinite where no path reaches.
std::vector<double> path_lengths(const std::vector<Vec3>& to, double link) {
  const std::size_t n = to.size();
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> d(n, inf);
  if (n == 0) return d;
  const std::size_t root = nearest_to(to);
  d[root] = norm(to[root]);
  std::vector<std::uint8_t> done(n, 0);
  for (;;) {
    std::size_t u = n;
    for (std::size_t k = 0; k < n; ++k)
      if (!done[k] && d[k] < inf && (u == n || d[k] < d[u])) u = k;
    if (u == n) return d;
    done[u] = 1;
    for (std::size_t k = 0; k < n; ++k) {
      const double step = norm(to[k] - to[u]);  // positions relative to the same nucleus
      if (!done[k] && step < link) d[k] = std::min(d[k], d[u] + step);
    }
  }
}
}  // namespace

std::vector<std::uint8_t> split_along_cell(const std::vector<Vec3>& to_a, const std::vector<Vec3>& to_b, double link,
                                           double min_fraction) {
  const std::size_t n = to_a.size();
  const std::vector<double> da = path_lengths(to_a, link), db = path_lengths(to_b, link);
  // g = d_a - d_b (-inf: reached from a only, +inf: from b only); SCEs neither path reaches (in
  // pieces of the mother apart from both nuclei) take no part in the balancing: the smaller side's
  // reached SCEs are one connected piece, and with the pieces apart on its side it holds exactly
  // ceil(min_fraction n).
  std::vector<double> g(n);
  std::vector<std::size_t> reached, apart;
  for (std::size_t k = 0; k < n; ++k) {
    if (std::isfinite(da[k]) || std::isfinite(db[k])) {
      g[k] = da[k] - db[k];  // (never inf - inf here)
      reached.push_back(k);
    } else {
      apart.push_back(k);
    }
  }
  std::vector<std::uint8_t> side(n);
  for (std::size_t k : reached) side[k] = g[k] > 0.0 ? 1 : 0;
  // Each piece apart goes whole to the nucleus nearer its centroid (a piece split between the
  // sides would be cut again by join_fragments).
  const std::vector<std::size_t> piece = piece_labels(apart.size(), [&](std::size_t p, std::size_t q) {
    return norm2(to_a[apart[p]] - to_a[apart[q]]) < link * link;
  });
  std::vector<Vec3> sum_a(apart.size()), sum_b(apart.size());
  for (std::size_t p = 0; p < apart.size(); ++p) sum_a[piece[p]] += to_a[apart[p]], sum_b[piece[p]] += to_b[apart[p]];
  for (std::size_t p = 0; p < apart.size(); ++p) side[apart[p]] = norm2(sum_b[piece[p]]) < norm2(sum_a[piece[p]]) ? 1 : 0;
  const auto least = static_cast<std::size_t>(std::ceil(min_fraction * static_cast<double>(n)));
  const auto on_b = static_cast<std::size_t>(std::count(side.begin(), side.end(), std::uint8_t{1}));
  if (on_b >= least && n - on_b >= least) return side;
  const bool b_small = on_b < least;
  // By g, then by path length to the small side's nucleus: every prefix stays connected (an SCE's
  // predecessor towards that nucleus has g no further from it and a shorter path).
  const std::vector<double>& near = b_small ? db : da;
  std::stable_sort(reached.begin(), reached.end(), [&](std::size_t x, std::size_t y) {
    const double gx = b_small ? -g[x] : g[x], gy = b_small ? -g[y] : g[y];
    return gx != gy ? gx < gy : near[x] < near[y];
  });
  // The small side: exactly `least`, counting the unreached SCEs already on it.
  const std::uint8_t small = b_small ? 1 : 0;
  std::size_t pick = least;
  for (std::size_t k : apart)
    if (side[k] == small && pick > 0) --pick;
  for (std::size_t r = 0; r < reached.size(); ++r) side[reached[r]] = r < pick ? small : static_cast<std::uint8_t>(1 - small);
  return side;
}

std::vector<std::uint8_t> split_mother(const std::vector<Vec3>& to_a, const std::vector<Vec3>& to_b, double link,
                                       double min_fraction) {
  const auto least = static_cast<std::size_t>(std::ceil(min_fraction * static_cast<double>(to_a.size())));
  auto smaller = [](const std::vector<std::uint8_t>& side) {
    const auto on_b = static_cast<std::size_t>(std::count(side.begin(), side.end(), std::uint8_t{1}));
    return std::min(on_b, side.size() - on_b);
  };
  // Each daughter keeps the piece around its own nucleus (not a larger piece apart from it).
  const std::array<std::size_t, 2> anchor{nearest_to(to_a), nearest_to(to_b)};
  std::vector<std::uint8_t> nearest = nearer_to_b(to_a, to_b);
  join_fragments(to_a, nearest, link, anchor);
  if (smaller(nearest) >= least) return nearest;
  std::vector<std::uint8_t> along = split_along_cell(to_a, to_b, link, min_fraction);
  join_fragments(to_a, along, link, anchor);  // (fragments of the larger side at ties in g)
  return smaller(along) >= smaller(nearest) ? along : nearest;
}

void join_fragments(const std::vector<Vec3>& position, std::vector<std::uint8_t>& side, double link,
                    std::array<std::size_t, 2> keep) {
  const std::size_t n = position.size();
  auto linked = [&](std::size_t a, std::size_t b) { return norm2(position[a] - position[b]) < link * link; };
  // One piece at a time, the smallest first: moving it may join two pieces of the other side.
  for (std::size_t round = 0; round < n; ++round) {
    const std::vector<std::size_t> root =
        piece_labels(n, [&](std::size_t a, std::size_t b) { return side[a] == side[b] && linked(a, b); });
    std::vector<std::size_t> size(n, 0);
    for (std::size_t a = 0; a < n; ++a) ++size[root[a]];
    std::size_t main_piece[2] = {n, n};  // each side's main piece: its anchor's, else its largest
    for (std::size_t a = 0; a < n; ++a)
      if (root[a] == a && (main_piece[side[a]] == n || size[a] > size[main_piece[side[a]]])) main_piece[side[a]] = a;
    for (std::uint8_t x = 0; x < 2; ++x)
      if (keep[x] < n && side[keep[x]] == x) main_piece[x] = root[keep[x]];
    // The smallest piece that is not its side's main piece and touches the other side.
    std::size_t pick = n;
    for (std::size_t a = 0; a < n; ++a) {
      const std::size_t r = root[a];
      if (r == main_piece[side[a]] || (pick != n && size[r] >= size[pick])) continue;
      for (std::size_t b = 0; b < n; ++b)
        if (side[b] != side[a] && linked(a, b)) {
          pick = r;
          break;
        }
    }
    if (pick == n) return;
    const std::uint8_t from = side[pick];
    for (std::size_t a = 0; a < n; ++a)
      if (side[a] == from && root[a] == pick) side[a] = 1 - from;
  }
}

double copy_interval(const CycleTimer& tr) { return tr.duration / std::max<std::uint32_t>(1, tr.insertions); }

double next_copy(const CycleModel& m, const CycleTimer& tr) {
  const bool growing = tr.phase >= 0 && m.phases[tr.phase].action == PhaseAction::Grow && tr.grown < tr.insertions;
  return growing ? tr.start + tr.grown * copy_interval(tr) : std::numeric_limits<double>::infinity();
}

PhaseEntry enter_next_phase(const CycleModel& m, CycleTimer& tr, double t, std::uint64_t seed, std::uint64_t cell) {
  PhaseEntry entry{PhaseAction::Rest, {}};
  if (tr.phase >= 0 && m.phases[tr.phase].action == PhaseAction::Cytokinesis && tr.second_nucleus != 0) {
    entry.released = {tr.first_nucleus, tr.second_nucleus};
    tr.first_nucleus = tr.second_nucleus = 0;
  }
  tr.phase = tr.phase < 0 ? m.start : m.phases[tr.phase].next;
  tr.start = t;
  tr.duration = draw_duration(m.phases[tr.phase], {seed, rng::Stream::CellCycle, tr.entries, cell});
  ++tr.entries;
  entry.action = m.phases[tr.phase].action;
  return entry;
}

void start_growth(CycleTimer& tr, std::uint32_t sces, std::uint32_t type_reference, bool to_type) {
  const std::uint32_t target = to_type ? 2 * type_reference : 2 * sces;
  tr.grown = 0;
  tr.insertions = target > sces ? target - sces : 0;
}

Vec3 spindle_axis(const Shape& shape, int dim, std::uint64_t seed, const CycleTimer& tr, std::uint64_t cell) {
  const auto g = rng::normals({seed, rng::Stream::CellCycle, tr.entries, cell}, std::uint64_t{1} << 32);
  const Vec3 axis = shape.elongation > 1.05 ? shape.major : Vec3{g[0], g[1], dim == 3 ? g[2] : 0.0};
  return (1.0 / norm(axis)) * axis;
}

CycleTimer divide(CycleTimer& mother, double t) {
  mother.born = t;
  ++mother.generation;
  CycleTimer daughter = mother;
  daughter.entries = 1;  // its draws: keyed by its own id
  daughter.first_nucleus = daughter.second_nucleus = 0;
  return daughter;
}

bool spindle_drives(const CycleModel& m, const CycleTimer& tr) {
  if (tr.phase < 0 || tr.second_nucleus == 0) return false;
  const PhaseAction act = m.phases[tr.phase].action;
  return act == PhaseAction::Mitosis || act == PhaseAction::Cytokinesis;
}

Cell daughter_of(const Cell& mother) {
  Cell d;
  d.type = mother.type;
  d.alive = true;
  d.elements = 0;
  d.polarity = mother.polarity;
  d.elongation = 0.0;
  d.phase = mother.phase;
  d.signal = mother.signal;  // the same molecules per cell: each daughter presents the mother's levels
  return d;
}

std::array<Vec3, 2> spindle_forces(const Box& box, const Vec3& centroid, const Pole& a, const Pole& b, const Vec3& axis,
                                   double f_s, double u0, double r_eq) {
  const Vec3 ab = box.minimum_image(b.position - a.position);
  const Vec3 u = norm(ab) > 1e-3 * a.radius ? (1.0 / norm(ab)) * ab : axis;
  const double L = a.radius + b.radius;
  const double k = f_s * u0 / r_eq * b.phi / L;  // N/m
  return {k * box.minimum_image(centroid - 0.5 * L * u - a.position),
          k * box.minimum_image(centroid + 0.5 * L * u - b.position)};
}

Vec3 centering_force(const Box& box, const Vec3& centroid, const Vec3& nucleus, double nucleus_radius, double f_c,
                     double u0, double r_eq) {
  return f_c * u0 / (r_eq * nucleus_radius) * box.minimum_image(centroid - nucleus);
}

}  // namespace sempp::cell
