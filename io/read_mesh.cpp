#include "io/read_mesh.h"

#include "core/atomic_file.h"
#include "core/errors.h"
#include "io/formats.h"

#include <cmath>

namespace ecgtwin {
namespace {

bool is_opencarp(const std::string& ext) {
  return ext == "elem" || ext == "pts" || ext == "lon" || ext == "belem" || ext == "bpts" || ext == "blon";
}

bool is_assimp(const std::string& ext) {
  return ext == "stl" || ext == "obj" || ext == "ply" || ext == "off";
}

std::string strip_extension(const std::string& path) {
  return path.substr(0, path.size() - extension_of(path).size() - 1);
}

double file_scale(const std::string& path, const std::string& units) {
  return mm_per_unit(units.empty() ? native_units(path) : units);
}

} // namespace

double mm_per_unit(const std::string& units) {
  if (units == "mm") return 1.0;
  if (units == "um" || units == "µm") return 1e-3;
  if (units == "cm") return 10.0;
  if (units == "m") return 1000.0;
  throw UsageError("unknown unit '" + units + "' (use mm, um, cm or m)");
}

std::string native_units(const std::string& path) {
  return is_opencarp(extension_of(path)) ? "um" : "mm";
}

namespace {

/// "unknown volume mesh format '.xyz'", or for a name without extension that it has none.
std::string format_word(const std::string& ext, const std::string& kind) {
  if (ext.empty()) return "no file extension: the " + kind + " format is chosen by the extension";
  return "unknown " + kind + " format '." + ext + "'";
}

/// Gmsh, Medit and openCARP readers refuse a tet that repeats a point (a zero-volume cell
/// with three distinct points); so the writers of those formats refuse it too, naming it,
/// instead of writing a file that cannot be read back.
void check_no_repeated_points(const TetMesh& mesh, const std::string& path) {
  for (Eigen::Index t = 0; t < mesh.T.rows(); ++t)
    for (int a = 0; a < 4; ++a)
      for (int b = a + 1; b < 4; ++b)
        if (mesh.T(t, a) == mesh.T(t, b))
          throw FormatError(path, "tet " + std::to_string(t) + " repeats point " + std::to_string(mesh.T(t, a)) +
                                      "; the ." + extension_of(path) +
                                      " reader refuses such a cell, so it is not written (use .vtu or .vtk)");
}

} // namespace

bool is_volume_format(const std::string& path) {
  const std::string ext = extension_of(path);
  return ext == "vtu" || ext == "vtk" || ext == "msh" || ext == "mesh" || is_opencarp(ext);
}

bool is_surface_format(const std::string& path) {
  const std::string ext = extension_of(path);
  return ext == "vtp" || ext == "vtk" || ext == "msh" || ext == "mesh" || is_assimp(ext);
}

TetMesh read_mesh(const std::string& path, const ReadOptions& options) {
  const std::string ext = extension_of(path);
  TetMesh m;
  if (ext == "vtu") m = io::read_vtu(path);
  else if (ext == "vtk") m = io::read_vtk(path);
  else if (ext == "msh") m = io::read_msh(path);
  else if (ext == "mesh") m = io::read_medit(path);
  else if (is_opencarp(ext)) m = io::read_opencarp(strip_extension(path), ext[0] == 'b');
  else throw UsageError(path + ": " + format_word(ext, "volume mesh") +
                        " (use .vtu, .vtk, .msh, .mesh, .elem or .belem)");
  check_shapes(m, path);
  const double s = file_scale(path, options.units);
  if (s != 1.0) m.V *= s;
  return m;
}

void write_mesh(const std::string& path, const TetMesh& mesh, const WriteOptions& options) {
  check_shapes(mesh, path);
  const std::string ext = extension_of(path);
  const double s = file_scale(path, options.units);
  const TetMesh* out = &mesh;
  TetMesh scaled;
  if (s != 1.0) {
    scaled = mesh;
    scaled.V /= s;
    out = &scaled;
  }
  if (is_opencarp(ext) || ext == "msh" || ext == "mesh") check_no_repeated_points(mesh, path);
  if (is_opencarp(ext)) {
    // The extension decides: .elem/.pts/.lon text, .belem/.bpts/.blon binary.
    WriteOptions o = options;
    o.binary = ext[0] == 'b';
    io::write_opencarp(strip_extension(path), *out, o);
    return;
  }
  AtomicFile file(path);
  if (ext == "vtu") io::write_vtu(file.stream(), *out, options);
  else if (ext == "vtk") io::write_vtk(file.stream(), *out, options);
  else if (ext == "msh") io::write_msh(file.stream(), *out, options);
  else if (ext == "mesh") io::write_medit(file.stream(), *out, options);
  else throw UsageError(path + ": " + format_word(ext, "volume mesh") + " (use .vtu, .vtk, .msh, .mesh, .elem or .belem)");
  file.commit();
}

SurfaceMesh read_surface(const std::string& path, const ReadOptions& options) {
  const std::string ext = extension_of(path);
  SurfaceMesh m;
  if (ext == "vtp") m = io::read_vtp(path);
  else if (ext == "vtk") m = io::read_vtk_surface(path);
  else if (ext == "msh") m = io::read_msh_surface(path);
  else if (ext == "mesh") m = io::read_medit_surface(path);
  else if (is_assimp(ext)) m = io::read_assimp(path);
  else throw UsageError(path + ": " + format_word(ext, "surface") +
                        " (use .vtp, .vtk, .stl, .obj, .ply, .off, .msh or .mesh)");
  check_shapes(m, path);
  const double s = file_scale(path, options.units);
  if (s != 1.0) m.V *= s;
  return m;
}

ModelOrSurface read_model_or_surface(const std::string& path, const ReadOptions& options) {
  const bool volume = is_volume_format(path), surface = is_surface_format(path);
  ModelOrSurface out;
  if (surface && !volume) {
    out.surface = read_surface(path, options);
  } else if (surface && volume) {
    try {
      out.model = read_mesh(path, options);
    } catch (const FormatError& model_error) {
      try {
        out.surface = read_surface(path, options);
      } catch (const FormatError&) {
        throw model_error;
      }
    }
  } else {
    out.model = read_mesh(path, options);
  }
  return out;
}

void write_surface(const std::string& path, const SurfaceMesh& mesh, const WriteOptions& options) {
  check_shapes(mesh, path);
  const std::string ext = extension_of(path);
  const double s = file_scale(path, options.units);
  const SurfaceMesh* out = &mesh;
  SurfaceMesh scaled;
  if (s != 1.0) {
    scaled = mesh;
    scaled.V /= s;
    out = &scaled;
  }
  AtomicFile file(path);
  if (ext == "vtp") io::write_vtp(file.stream(), *out, options);
  else if (ext == "vtk") io::write_vtk_surface(file.stream(), *out, options);
  else if (ext == "msh") io::write_msh_surface(file.stream(), *out, options);
  else if (ext == "mesh") io::write_medit_surface(file.stream(), *out, options);
  else if (is_assimp(ext)) io::write_assimp(file.stream(), ext, *out, options);
  else throw UsageError(path + ": " + format_word(ext, "surface") + " (use .vtp, .vtk, .stl, .obj, .ply, .off, .msh or .mesh)");
  file.commit();
}

} // namespace ecgtwin
