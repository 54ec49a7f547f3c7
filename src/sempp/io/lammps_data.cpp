#include "sempp/io/lammps_data.hpp"

#include <algorithm>
#include <limits>
#include <sstream>

namespace sempp::io {

std::string lammps_data(const Engine& e, const std::string& title, double pad) {
  const ElementStore& s = e.elements;
  const Box& box = e.config().box;
  Vec3 lo, hi;
  for (int a = 0; a < 3; ++a) lo[a] = std::numeric_limits<double>::infinity(), hi[a] = -lo[a];
  for (Slot i = 0; i < s.slots(); ++i)
    if (s.alive(i))
      for (int a = 0; a < 3; ++a) lo[a] = std::min(lo[a], s.position[i][a]), hi[a] = std::max(hi[a], s.position[i][a]);
  for (int a = 0; a < 3; ++a) {
    if (a < box.dim && box.periodic(a)) {
      lo[a] = box.lo[a], hi[a] = box.hi[a];
    } else {
      if (s.live() == 0) lo[a] = hi[a] = 0.0;
      lo[a] -= pad, hi[a] += pad;
    }
  }
  int types = 1;
  for (Slot i = 0; i < s.slots(); ++i)
    if (s.alive(i)) types = std::max(types, static_cast<int>(s.type[i]) + 1);
  std::ostringstream out;
  out.precision(17);
  out << title << "\n\n" << s.live() << " atoms\n" << types << " atom types\n\n";
  const char* axis[] = {"x", "y", "z"};
  for (int a = 0; a < 3; ++a) out << lo[a] << ' ' << hi[a] << ' ' << axis[a] << "lo " << axis[a] << "hi\n";
  out << "\nAtoms # molecular\n\n";
  for (Slot i = 0; i < s.slots(); ++i)
    if (s.alive(i))
      out << s.id[i] + 1 << ' ' << s.cell[i] + 1 << ' ' << s.type[i] + 1 << ' ' << s.position[i].x << ' '
          << s.position[i].y << ' ' << s.position[i].z << '\n';
  out << "\nProperties\n\n";
  for (Slot i = 0; i < s.slots(); ++i)
    if (s.alive(i))
      out << s.id[i] + 1 << ' ' << s.phi[i] << ' ' << static_cast<int>(s.phi_state[i]) << ' '
          << (s.kind[i] == ElementKind::Nucleus ? s.radius[i] : 0.0) << '\n';
  return out.str();
}

}  // namespace sempp::io
