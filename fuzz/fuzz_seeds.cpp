// Writes small valid meshes in every format into DIR/<target>/ (seed corpus of fuzz/run.sh),
// in the input layout of each fuzz target (see fuzz_reader.cpp).
#include "io/dat.h"
#include "io/formats.h"
#include "io/igb.h"
#include "io/npy.h"
#include "io/vtx.h"
#include "geometry/make_block.h"

#include <fstream>
#include <sstream>
#include <string>

using namespace ecgtwin;

namespace {

std::string dir;

std::string slurp(const std::string& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void seed(const std::string& target, const std::string& name, const std::string& bytes) {
  std::ofstream(dir + "/" + target + "/" + name, std::ios::binary) << bytes;
}

template <class F>
std::string written(F&& f) {
  std::ostringstream os;
  f(os);
  return os.str();
}

} // namespace

int main(int argc, char** argv) {
  if (argc != 2) return 2;
  dir = argv[1];
  BlockOptions o;
  o.nx = 2; o.ny = 1; o.nz = 1;
  TetMesh m = make_block(o);
  m.tag.resize(m.T.rows());
  for (Eigen::Index t = 0; t < m.T.rows(); ++t) m.tag(t) = 1 + static_cast<int>(t % 3);
  m.fibre = Vectors::Constant(m.T.rows(), 3, 0.5);
  SurfaceMesh s;
  s.V = m.V;
  s.F = m.T.leftCols<3>();
  s.label = m.tag;
  for (bool binary : {false, true}) {
    WriteOptions w;
    w.binary = binary;
    const std::string b = binary ? "bin" : "ascii";
    seed("vtu", b + ".vtu", written([&](std::ostream& os) { io::write_vtu(os, m, w); }));
    seed("vtp", b + ".vtp", written([&](std::ostream& os) { io::write_vtp(os, s, w); }));
    seed("vtk", b + ".vtk", written([&](std::ostream& os) { io::write_vtk(os, m, w); }));
    seed("vtk", b + "_surf.vtk", written([&](std::ostream& os) { io::write_vtk_surface(os, s, w); }));
    seed("msh", b + ".msh", written([&](std::ostream& os) { io::write_msh(os, m, w); }));
    seed("msh", b + "_surf.msh", written([&](std::ostream& os) { io::write_msh_surface(os, s, w); }));
    const std::string base = dir + "/oc_" + b;
    io::write_opencarp(base, m, w);
    const std::string x = binary ? "b" : "";
    seed("opencarp", b, (binary ? "B" : "T") + slurp(base + "." + x + "pts") + "\n@@\n" +
                            slurp(base + "." + x + "elem") + "\n@@\n" + slurp(base + "." + x + "lon"));
    const char* exts[] = {"stl", "obj", "ply", "off"};
    for (int e = 0; e < 4; ++e)
      seed("assimp", b + "." + exts[e],
           std::string(1, char(e)) + written([&](std::ostream& os) { io::write_assimp(os, exts[e], s, w); }));
  }
  // The arrays target: a selector byte (0 .igb, 1 .npy, 2 .dat, 3 .vtx), then the file.
  const Eigen::MatrixXf series = Eigen::MatrixXf::Random(3, 5);
  write_igb(dir + "/a.igb", series, TimeAxis{0, 2, 3});
  seed("arrays", "a.igb", std::string(1, '\0') + slurp(dir + "/a.igb"));
  seed("arrays", "a.npy", "\1" + written([&](std::ostream& os) { write_npy(os, RowMatrix::Random(4, 3)); }));
  write_dat(dir + "/a.dat", Eigen::VectorXd::LinSpaced(6, -1, 40));
  seed("arrays", "a.dat", "\2" + slurp(dir + "/a.dat"));
  write_vtx(dir + "/a.vtx", VertexList{{0, 4, 7}, "extra"});
  seed("arrays", "a.vtx", "\3" + slurp(dir + "/a.vtx"));
  WriteOptions w;
  seed("medit", "vol.mesh", written([&](std::ostream& os) { io::write_medit(os, m, w); }));
  seed("medit", "surf.mesh", written([&](std::ostream& os) { io::write_medit_surface(os, s, w); }));
  return 0;
}
