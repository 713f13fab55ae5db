#pragma once
/// One reader and one writer for every mesh format, dispatching on the extension:
///   volume:  .vtu (VTK XML), .vtk (legacy), .msh (Gmsh 4.1), .mesh (MEDIT),
///            .elem/.pts/.belem/.bpts (openCARP; any of them names the base)
///   surface: .vtp (VTK XML polydata), .vtk, .stl, .obj, .ply, .off (assimp), .msh, .mesh
/// Units: the library works in mm. A format's own unit is mm except openCARP (µm);
/// `units` overrides what the file's numbers mean on read, and what they should mean on
/// write ("mm", "um", "cm", "m").
#include "core/mesh.h"

#include <optional>
#include <string>

namespace ecgtwin {

struct ReadOptions {
  std::string units; ///< unit of the file's coordinates; "" = the format's own
};

struct WriteOptions {
  std::string units;    ///< unit to write coordinates in; "" = the format's own
  bool binary = true;   ///< binary where the format has both (VTU, VTK, msh, STL); openCARP: by extension
  bool compress = false;///< zlib compression where the format has it (VTU, VTP)
};

/// mm per unit ("um" -> 1e-3); throws UsageError on an unknown name.
double mm_per_unit(const std::string& units);
/// The unit a format stores when nothing else is said: "um" for openCARP, else "mm".
std::string native_units(const std::string& path);

bool is_volume_format(const std::string& path);
bool is_surface_format(const std::string& path);

/// Reads a tetrahedral mesh; throws FormatError ("file:line: ...") on malformed input
/// and IoError when the file cannot be read. Cells other than tets are refused by name.
TetMesh read_mesh(const std::string& path, const ReadOptions& options = {});
/// Writes atomically (temporary name, then rename).
void write_mesh(const std::string& path, const TetMesh& mesh, const WriteOptions& options = {});

SurfaceMesh read_surface(const std::string& path, const ReadOptions& options = {});
void write_surface(const std::string& path, const SurfaceMesh& mesh,
                   const WriteOptions& options = {});

/// What read_model_or_surface found: a model (tets) or a surface, exactly one of the two.
struct ModelOrSurface {
  std::optional<TetMesh> model;
  std::optional<SurfaceMesh> surface;
};

/// Reads a file that may hold a model or a surface: a surface-only format as a surface;
/// a format that holds either (.vtk, .msh, .mesh) as a model if it reads as one, else as
/// a surface, and if neither reads, throws the model reader's error; any other file as a
/// model (read_mesh's error for an extension it does not know).
ModelOrSurface read_model_or_surface(const std::string& path, const ReadOptions& options = {});

} // namespace ecgtwin
