// io_vtk_convert IN OUT [--ascii] [--zlib]: read_mesh/read_surface then write_mesh/
// write_surface with the chosen WriteOptions (surfaces when IN is .vtp or ends in
// .surface.vtk). Test helper for external_clients.py; errors -> one line, exit 3.
#include "core/atomic_file.h"
#include "core/errors.h"
#include "io/read_mesh.h"

#include <cstring>
#include <iostream>

int main(int argc, char** argv) {
  if (argc < 3) {
    std::cerr << "usage: io_vtk_convert IN OUT [--ascii] [--zlib] [--surface]\n";
    return 2;
  }
  ecgtwin::WriteOptions o;
  bool surface = ecgtwin::extension_of(argv[1]) == "vtp";
  for (int i = 3; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--ascii")) o.binary = false;
    else if (!std::strcmp(argv[i], "--zlib")) o.compress = true;
    else if (!std::strcmp(argv[i], "--surface")) surface = true;
    else return 2;
  }
  try {
    if (surface) ecgtwin::write_surface(argv[2], ecgtwin::read_surface(argv[1]), o);
    else ecgtwin::write_mesh(argv[2], ecgtwin::read_mesh(argv[1]), o);
  } catch (const std::exception& e) {
    std::cerr << "io_vtk_convert: " << e.what() << '\n';
    return 3;
  }
  return 0;
}
