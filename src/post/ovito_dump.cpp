#include "fluidbed/post/ovito_dump.hpp"

#include <fstream>
#include <iomanip>
#include <sstream>
#include <stdexcept>

#include "fluidbed/io/atomic_file.hpp"

namespace fluidbed {

std::string ovito_dump_frame(const Snapshot& s, const Vec3& box_m) {
  std::ostringstream os;
  os << std::setprecision(9);
  const ParticleState& p = s.particles;
  // ITEM: TIME is what recent LAMMPS writes; OVITO shows it as the frame's Time attribute.
  os << "ITEM: TIME\n" << s.metadata.time_s << "\nITEM: TIMESTEP\n" << s.metadata.step << "\n"
     << "ITEM: NUMBER OF ATOMS\n" << p.size() << "\n"
     << "ITEM: BOX BOUNDS ff ff ff\n"
     << 0.0 << " " << box_m.x() << "\n" << 0.0 << " " << box_m.y() << "\n" << 0.0 << " " << box_m.z() << "\n"
     << "ITEM: ATOMS id type x y z quatw quati quatj quatk shapex shapey shapez radius vx vy vz\n";
  const double r = s.shape.radius_m, l = s.shape.shaft_length_m;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Quat& q = p.orientation[i];
    const Vec3& x = p.position[i];
    const Vec3& v = p.velocity[i];
    os << p.id[i] << " 1 " << x.x() << " " << x.y() << " " << x.z() << " " << q.w() << " " << q.x() << " " << q.y()
       << " " << q.z() << " " << r << " " << r << " " << l << " " << r << " " << v.x() << " " << v.y() << " "
       << v.z() << "\n";
  }
  return os.str();
}

void write_ovito_dump(const std::filesystem::path& file, const std::vector<std::filesystem::path>& snapshots,
                      const Vec3& box_m) {
  AtomicFile out(file);
  {
    std::ofstream os(out.temporary_path(), std::ios::binary | std::ios::trunc);
    if (!os) throw std::runtime_error("cannot write " + out.temporary_path().string());
    for (const auto& path : snapshots) os << ovito_dump_frame(read_snapshot(path), box_m);
    os.flush();
    if (!os) throw std::runtime_error("write failed (disk full?): " + out.temporary_path().string());
  }
  out.commit();
}

}  // namespace fluidbed
