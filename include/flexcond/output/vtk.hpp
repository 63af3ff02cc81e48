#pragma once
// The deformed meshes of a scene's bodies as a VTK XML time series for ParaView: one .vtu a
// frame (all drawn bodies in one unstructured grid; point data elastic_displacement, the global
// A Phi_k a of each node; cell data body) and a .pvd collection that names every frame with its
// time, rewritten at each frame so it is complete whenever the run stops. Not for the step: it
// allocates and writes files.
#include <array>
#include <cstdio>
#include <string>
#include <vector>

#include "flexcond/output/visual_mesh.hpp"
#include "flexcond/system/state.hpp"

namespace flexcond::output {

template <class SceneT>
class VtkSeries {
 public:
  /// meshes[b]: body b's visual part, or nullptr to leave the body out.
  using Meshes = std::array<const VisualMesh*, SceneT::num_bodies>;

  /// Frames go to `directory`/`name`_000000.vtu ... and `directory`/`name`.pvd (the directory
  /// must exist). A mesh whose mode count differs from its body's makes every write fail.
  VtkSeries(std::string directory, std::string name, const Meshes& meshes)
      : dir_(std::move(directory)), name_(std::move(name)), meshes_(meshes) {
    for (int b = 0; b < SceneT::num_bodies; ++b) {
      const VisualMesh* m = meshes_[static_cast<std::size_t>(b)];
      if (!m) continue;
      const std::string bad = m->check();
      if (!bad.empty()) message_ = "body " + std::to_string(b) + "'s visual mesh: " + bad;
      else if (m->num_modes() != SceneT::nm[b])
        message_ = "body " + std::to_string(b) + " has " + std::to_string(SceneT::nm[b]) + " modes, its visual mesh " +
                   std::to_string(m->num_modes());
    }
  }

  /// Writes the frame of `state` at `time`; false (and message()) when it cannot.
  bool write(const system::State<SceneT>& state, double time) {
    if (!message_.empty()) return false;
    char file[64];
    std::snprintf(file, sizeof file, "_%06d.vtu", static_cast<int>(times_.size()));
    const std::string vtu = name_ + file;
    if (!write_vtu(dir_ + "/" + vtu, state)) return false;
    times_.push_back(time);
    files_.push_back(vtu);
    return write_pvd();
  }

  const std::string& message() const noexcept { return message_; }
  int frames() const noexcept { return static_cast<int>(times_.size()); }
  std::string pvd_path() const { return dir_ + "/" + name_ + ".pvd"; }

 private:
  bool fail(const std::string& what) {
    message_ = what;
    return false;
  }

  bool write_vtu(const std::string& path, const system::State<SceneT>& state) {
    std::FILE* f = std::fopen(path.c_str(), "w");
    if (!f) return fail("cannot write " + path);
    long points = 0, cells = 0, conn = 0;
    for (const VisualMesh* m : meshes_)
      if (m) {
        points += m->num_nodes();
        cells += m->num_cells();
        conn += static_cast<long>(m->cell_nodes.size());
      }
    std::fprintf(f,
                 "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" "
                 "header_type=\"UInt64\">\n<UnstructuredGrid>\n<Piece NumberOfPoints=\"%ld\" NumberOfCells=\"%ld\">\n",
                 points, cells);
    // Global node positions r + A (s_k + Phi_k a) and elastic displacements A Phi_k a.
    std::vector<double> x, u;
    x.reserve(static_cast<std::size_t>(3 * points));
    u.reserve(static_cast<std::size_t>(3 * points));
    for (int b = 0; b < SceneT::num_bodies; ++b) {
      const VisualMesh* m = meshes_[static_cast<std::size_t>(b)];
      if (!m) continue;
      const Vector3d r = state.position(b).template cast<double>();
      const Matrix3d A = state.rotation(b).template cast<double>().normalized().toRotationMatrix();
      const Eigen::VectorXd a = state.q.segment(SceneT::q_offset(b) + 7, SceneT::nm[b]).template cast<double>();
      for (int k = 0; k < m->num_nodes(); ++k) {
        const Vector3d e = a.size() ? Vector3d(A * (m->modes.template middleRows<3>(3 * k) * a)) : Vector3d::Zero();
        const Vector3d p = r + A * m->nodes[static_cast<std::size_t>(k)] + e;
        for (int d = 0; d < 3; ++d) {
          x.push_back(p[d]);
          u.push_back(e[d]);
        }
      }
    }
    std::fprintf(f, "<PointData Vectors=\"elastic_displacement\">\n<DataArray type=\"Float64\" Name=\"elastic_displacement\" "
                    "NumberOfComponents=\"3\" format=\"ascii\">\n");
    for (std::size_t i = 0; i < u.size(); i += 3) std::fprintf(f, "%.17g %.17g %.17g\n", u[i], u[i + 1], u[i + 2]);
    std::fprintf(f, "</DataArray>\n</PointData>\n<CellData Scalars=\"body\">\n<DataArray type=\"Int32\" Name=\"body\" format=\"ascii\">\n");
    for (int b = 0; b < SceneT::num_bodies; ++b)
      if (const VisualMesh* m = meshes_[static_cast<std::size_t>(b)])
        for (int c = 0; c < m->num_cells(); ++c) std::fprintf(f, "%d\n", b);
    std::fprintf(f, "</DataArray>\n</CellData>\n<Points>\n<DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">\n");
    for (std::size_t i = 0; i < x.size(); i += 3) std::fprintf(f, "%.17g %.17g %.17g\n", x[i], x[i + 1], x[i + 2]);
    std::fprintf(f, "</DataArray>\n</Points>\n<Cells>\n<DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n");
    long first = 0;
    for (const VisualMesh* m : meshes_)
      if (m) {
        for (std::size_t i = 0; i < m->cell_nodes.size(); ++i)
          std::fprintf(f, "%ld%s", first + m->cell_nodes[i], (i + 1) % 20 ? " " : "\n");
        std::fprintf(f, "\n");
        first += m->num_nodes();
      }
    std::fprintf(f, "</DataArray>\n<DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n");
    long end = 0;
    for (const VisualMesh* m : meshes_)
      if (m)
        for (int c = 0; c < m->num_cells(); ++c) {
          end += cell_node_count(m->cell_types[static_cast<std::size_t>(c)]);
          std::fprintf(f, "%ld\n", end);
        }
    std::fprintf(f, "</DataArray>\n<DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">\n");
    for (const VisualMesh* m : meshes_)
      if (m)
        for (std::uint8_t t : m->cell_types) std::fprintf(f, "%d\n", t);
    std::fprintf(f, "</DataArray>\n</Cells>\n</Piece>\n</UnstructuredGrid>\n</VTKFile>\n");
    (void)conn;
    if (std::fclose(f) != 0) return fail("writing " + path + " failed");
    return true;
  }

  bool write_pvd() {
    const std::string path = pvd_path();
    std::FILE* f = std::fopen(path.c_str(), "w");
    if (!f) return fail("cannot write " + path);
    std::fprintf(f, "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n<Collection>\n");
    for (std::size_t i = 0; i < times_.size(); ++i)
      std::fprintf(f, "<DataSet timestep=\"%.17g\" part=\"0\" file=\"%s\"/>\n", times_[i], files_[i].c_str());
    std::fprintf(f, "</Collection>\n</VTKFile>\n");
    if (std::fclose(f) != 0) return fail("writing " + path + " failed");
    return true;
  }

  std::string dir_, name_;
  Meshes meshes_;
  std::vector<double> times_;
  std::vector<std::string> files_;
  std::string message_;
};

}  // namespace flexcond::output
