// Writes the meshes the mesh_tools CLI tests run on into the folder given as argv[1]:
//   block.vtu          4x3x2 cubes of 2.5 mm (box 10 x 7.5 x 5 mm), tag 1 (myocardium)
//                      for x < 5, tag 2 (lv_blood) for x > 5; valid
//   inverted.vtu       block.vtu with tet 17 flipped (one inverted tet)
//   block_surface.vtp  the closed outward boundary of block.vtu
#include "geometry/boundary.h"
#include "io/read_mesh.h"
#include "geometry/make_block.h"

#include <iostream>
#include <utility>

int main(int argc, char** argv) {
  using namespace ecgtwin;
  if (argc != 2) {
    std::cerr << "usage: make_test_meshes DIR\n";
    return 2;
  }
  const std::string dir = argv[1];
  BlockOptions o;
  o.nx = 4; o.ny = 3; o.nz = 2;
  o.size = {10, 7.5, 5};
  TetMesh m = make_block(o);
  for (Eigen::Index t = 0; t < m.T.rows(); ++t) {
    double cx = 0;
    for (int k = 0; k < 4; ++k) cx += m.V(m.T(t, k), 0) / 4;
    m.tag[t] = cx < 5 ? 1 : 2;
  }
  write_mesh(dir + "/block.vtu", m);
  write_surface(dir + "/block_surface.vtp", to_surface(m, boundary_of(m, {1, 2})));
  std::swap(m.T(17, 2), m.T(17, 3));
  write_mesh(dir + "/inverted.vtu", m);
  return 0;
}
