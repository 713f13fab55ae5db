// STL (ASCII/binary), OBJ, PLY (ASCII/binary) and OFF surfaces through assimp (OFF is
// written here: assimp 5.2 has no OFF exporter). Reading
// drops normals, colours and texture coordinates and joins identical vertices, so the
// triangles of an STL file share their points. Labels and data arrays are not stored by
// these formats; coordinates pass through assimp as float32.
#include <algorithm>
#include "core/parse_number.h"
#include "core/errors.h"
#include "io/formats.h"
#include "core/atomic_file.h"

#include <fstream>
#include <sstream>
#include "io/formats_text.h"

#include <assimp/Exporter.hpp>
#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <cctype>
#include <cfloat>
#include <cstdint>
#include <cstring>
#include <vector>
#include <cmath>
#include <memory>

namespace ecgtwin::io {

namespace {

// assimp 5.2's PLY parser can spin for minutes on a header whose element count is not a
// number, and it (or its post-processing) segfaults on a face index out of range or
// negative, so the whole PLY file is walked here first, ASCII or binary: the header
// ("ply", a known format, elements and typed properties, end_header within 64 KiB), then
// every row of every element, with each face index checked against the vertex count and
// the body checked for truncation.
struct PlyProperty {
  std::string name, type, count_type; ///< count_type: "" for a scalar, else a list
};
struct PlyElement {
  std::string name;
  unsigned long long count = 0;
  std::vector<PlyProperty> properties;
};

int ply_type_size(const std::string& t) {
  if (t == "char" || t == "uchar" || t == "int8" || t == "uint8") return 1;
  if (t == "short" || t == "ushort" || t == "int16" || t == "uint16") return 2;
  if (t == "int" || t == "uint" || t == "int32" || t == "uint32" || t == "float" || t == "float32") return 4;
  if (t == "double" || t == "float64") return 8;
  return 0;
}

/// Letters, digits and '_' only: what PLY writers use for element and property names.
bool is_ply_name(const std::string& name) {
  return !name.empty() && std::all_of(name.begin(), name.end(), [](unsigned char c) {
    return (c >= '0' && c <= '9') || (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_';
  });
}

/// The vertex element must hold x, y and z as plain (non-list) properties.
void check_ply_vertex(const std::string& path, const std::vector<PlyElement>& elements) {
  for (const auto& e : elements) {
    if (e.name != "vertex") continue;
    for (const char* axis : {"x", "y", "z"}) {
      const bool found = std::any_of(e.properties.begin(), e.properties.end(), [&](const PlyProperty& p) {
        return p.name == axis && p.count_type.empty();
      });
      if (!found) throw FormatError(path, std::string("PLY vertex element has no property '") + axis + "'");
    }
    return;
  }
  throw FormatError(path, "PLY file has no vertex element");
}

std::vector<PlyElement> parse_ply_header(const std::string& path, const std::string& data,
                                         std::string& format, size_t& body) {
  if (data.compare(0, 3, "ply") != 0) throw FormatError(path, 1, "not a PLY file (no 'ply' magic)");
  std::vector<PlyElement> elements;
  size_t pos = 0;
  for (long number = 1; pos < data.size() && pos < 65536; ++number) {
    size_t end = data.find('\n', pos);
    if (end == std::string::npos) break;
    std::string line = data.substr(pos, end - pos);
    pos = end + 1;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    std::istringstream tok(line);
    std::string word, a, b, c, extra;
    tok >> word;
    if (word == "end_header") {
      if (format.empty()) throw FormatError(path, number, "PLY header has no format line");
      body = pos;
      return elements;
    }
    if (word == "format") {
      tok >> format;
      if (format != "ascii" && format != "binary_little_endian" && format != "binary_big_endian")
        throw FormatError(path, number, "unknown PLY format '" + format + "'");
    } else if (word == "element") {
      if (!(tok >> a >> b) || (tok >> extra) || b.size() > 10 || b.find_first_not_of("0123456789") != std::string::npos)
        throw FormatError(path, number, "malformed PLY element line (expected 'element NAME COUNT')");
      // At most 10 digits (checked above): the count fits a long. Every row takes at least
      // one byte of the file: a larger count is a lie.
      const auto count = static_cast<unsigned long long>(*parse_long(b));
      if (count > data.size())
        throw FormatError(path, number, "PLY element '" + a + "' count " + b + " exceeds the file size");
      if (!is_ply_name(a)) throw FormatError(path, number, "PLY element name is not a plain word");
      elements.push_back({a, count, {}});
    } else if (word == "property") {
      if (elements.empty()) throw FormatError(path, number, "PLY property before any element");
      PlyProperty p;
      if (!(tok >> a)) throw FormatError(path, number, "malformed PLY property line");
      if (a == "list") {
        if (!(tok >> p.count_type >> p.type >> p.name) || !ply_type_size(p.count_type))
          throw FormatError(path, number, "malformed PLY list property line");
      } else if (!(tok >> p.name)) {
        throw FormatError(path, number, "malformed PLY property line");
      } else {
        p.type = a;
      }
      if (!ply_type_size(p.type)) throw FormatError(path, number, "unknown PLY property type '" + p.type + "'");
      // assimp splits the header by other rules than these: trailing words or odd bytes in a
      // name let the two read different layouts, and assimp then indexes out of bounds.
      if (tok >> extra) throw FormatError(path, number, "trailing text on a PLY property line");
      if (!is_ply_name(p.name)) throw FormatError(path, number, "PLY property name is not a plain word");
      elements.back().properties.push_back(p);
    } else if (word != "comment" && word != "obj_info" && word != "ply" && !word.empty()) {
      throw FormatError(path, number, "unknown PLY header line '" + word + "'");
    }
  }
  throw FormatError(path, "PLY header has no end_header within 64 KiB");
}

/// Reads one value of a PLY row at `pos` (binary: of type `type`; ASCII: a token).
double ply_value(const std::string& path, const std::string& data, const std::string& format,
                 const std::string& type, size_t& pos) {
  if (format == "ascii") {
    while (pos < data.size() && std::isspace((unsigned char)data[pos])) ++pos;
    const size_t start = pos;
    while (pos < data.size() && !std::isspace((unsigned char)data[pos])) ++pos;
    if (start == pos) throw FormatError(path, "PLY body ends early (truncated?)");
    const std::string token = data.substr(start, pos - start);
    const std::optional<double> v = parse_double(token);
    if (!v) throw FormatError(path, "PLY body: '" + token + "' is not a number");
    return *v;
  }
  const int n = ply_type_size(type);
  if (pos + size_t(n) > data.size()) throw FormatError(path, "PLY body ends early (truncated?)");
  unsigned char b[8];
  for (int i = 0; i < n; ++i) b[i] = (unsigned char)data[pos + size_t(format == "binary_big_endian" ? n - 1 - i : i)];
  pos += size_t(n);
  const bool is_signed = type[0] != 'u';
  if (type == "float" || type == "float32") { float f; std::memcpy(&f, b, 4); return f; }
  if (type == "double" || type == "float64") { double d; std::memcpy(&d, b, 8); return d; }
  unsigned long long u = 0;
  for (int i = n - 1; i >= 0; --i) u = (u << 8) | b[i];
  if (is_signed && n < 8 && (u >> (8 * n - 1))) return double((long long)u - (1LL << (8 * n)));
  return double(u);
}

// assimp reads a truncated STL as the triangles it got: an ASCII STL must end with its
// "endsolid" line and a binary one must hold exactly the 50 bytes per triangle its header
// counts.
void check_stl_size(const std::string& path, const std::string& data) {
  const bool ascii = data.compare(0, 5, "solid") == 0 && data.find("facet", 5) != std::string::npos;
  if (ascii) {
    size_t end = data.find_last_not_of(" \t\r\n");
    const size_t line = end == std::string::npos ? 0 : data.find_last_of('\n', end);
    const std::string last = data.substr(line == std::string::npos ? 0 : line + 1);
    if (last.compare(0, 8, "endsolid") != 0) throw FormatError(path, "ASCII STL does not end with 'endsolid' (truncated file?)");
    return;
  }
  if (data.size() < 84) throw FormatError(path, "binary STL shorter than its 84-byte header");
  std::uint32_t n = 0;
  std::memcpy(&n, data.data() + 80, 4);
  if (data.size() != 84 + 50ull * n)
    throw FormatError(path, "binary STL of " + std::to_string(data.size()) + " bytes, its header counts " + std::to_string(n) +
                                " triangles (" + std::to_string(84 + 50ull * n) + " bytes)");
}

void check_ply_body(const std::string& path, const std::string& data) {
  std::string format;
  size_t pos = 0;
  const std::vector<PlyElement> elements = parse_ply_header(path, data, format, pos);
  check_ply_vertex(path, elements);
  unsigned long long vertices = 0;
  for (const auto& e : elements)
    if (e.name == "vertex") vertices = e.count;
  for (const auto& e : elements) {
    for (unsigned long long row = 0; row < e.count; ++row)
      for (const auto& p : e.properties) {
        if (p.count_type.empty()) {
          ply_value(path, data, format, p.type, pos);
          continue;
        }
        const double n = ply_value(path, data, format, p.count_type, pos);
        if (!(n >= 0) || n != std::floor(n) || n > double(data.size()))
          throw FormatError(path, "PLY " + e.name + " " + std::to_string(row) + ": bad list length");
        const bool indices = e.name == "face" && (p.name == "vertex_indices" || p.name == "vertex_index");
        for (long long k = 0; k < (long long)n; ++k) {
          const double v = ply_value(path, data, format, p.type, pos);
          if (indices && (!(v >= 0) || v >= double(vertices) || v != std::floor(v)))
            throw FormatError(path, "face " + std::to_string(row) + ": vertex id " + std::to_string((long long)v) +
                                        " out of range (" + std::to_string(vertices) + " vertices)");
        }
      }
  }
}

} // namespace

// OFF is read by our own code: assimp 5.2's OFF importer reads out of bounds on
// malformed files (SEGV found by fuzz_assimp). OFF: "OFF", then "nv nf ne", nv lines
// "x y z", nf lines "n i0 .. i(n-1) [colour]"; '#' starts a comment. Triangles only.
SurfaceMesh read_off(const std::string& path) {
  const std::string data = read_file(path);
  TextScanner in(path, data, '#');
  if (in.token("OFF header") != "OFF") in.fail("expected the OFF header");
  const long long nv = in.integer("vertex count", 0, INT32_MAX);
  const long long nf = in.integer("face count", 0, INT32_MAX);
  in.integer("edge count", 0, INT64_MAX);
  in.check_count(nv, 6, "vertices");
  in.check_count(nf, 8, "faces");
  SurfaceMesh s;
  s.V.resize(Eigen::Index(nv), 3);
  for (Eigen::Index i = 0; i < nv; ++i)
    for (int k = 0; k < 3; ++k) s.V(i, k) = in.real("vertex coordinate");
  s.F.resize(Eigen::Index(nf), 3);
  for (Eigen::Index f = 0; f < nf; ++f) {
    const long long n = in.integer("face size", 0, INT32_MAX);
    if (n != 3) in.fail("face " + std::to_string(f) + " has " + std::to_string(n) + " vertices; only triangles are read");
    for (int k = 0; k < 3; ++k) s.F(f, k) = int(in.integer("vertex id", 0, nv - 1));
    in.skip_line(); // an optional colour
  }
  if (nf == 0) in.fail("no triangles");
  return s;
}

SurfaceMesh read_assimp(const std::string& path) {
  if (extension_of(path) == "off") return read_off(path);
  check_input_file(path);
  if (extension_of(path) == "ply") check_ply_body(path, read_file(path));
  if (extension_of(path) == "stl") check_stl_size(path, read_file(path));
  // Assimp logs through DefaultLogger only once one is created; we never create one, so
  // it stays silent and its errors reach us through GetErrorString().
  Assimp::Importer importer;
  importer.SetPropertyInteger(AI_CONFIG_PP_RVC_FLAGS,
                              aiComponent_NORMALS | aiComponent_TANGENTS_AND_BITANGENTS |
                                  aiComponent_COLORS | aiComponent_TEXCOORDS |
                                  aiComponent_BONEWEIGHTS | aiComponent_MATERIALS);
  const aiScene* scene =
      importer.ReadFile(path, aiProcess_RemoveComponent | aiProcess_JoinIdenticalVertices);
  if (!scene) {
    std::string why = importer.GetErrorString();
    while (!why.empty() && (why.back() == '\n' || why.back() == '\r')) why.pop_back();
    for (char& c : why)
      if (c == '\n' || c == '\r') c = ' ';
    throw FormatError(path, why.empty() ? "assimp could not read the file" : why);
  }
  size_t nv = 0, nf = 0;
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    nv += scene->mMeshes[m]->mNumVertices;
    nf += scene->mMeshes[m]->mNumFaces;
  }
  if (nf == 0) throw FormatError(path, "no triangles");
  SurfaceMesh s;
  s.V.resize(static_cast<Eigen::Index>(nv), 3);
  s.F.resize(static_cast<Eigen::Index>(nf), 3);
  Eigen::Index v0 = 0, f = 0;
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    const aiMesh* mesh = scene->mMeshes[m];
    for (unsigned i = 0; i < mesh->mNumVertices; ++i) {
      const aiVector3D& p = mesh->mVertices[i];
      if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
        throw FormatError(path, "vertex " + std::to_string(v0 + i) + " is not finite");
      s.V.row(v0 + i) << p.x, p.y, p.z;
    }
    for (unsigned i = 0; i < mesh->mNumFaces; ++i, ++f) {
      const aiFace& face = mesh->mFaces[i];
      if (face.mNumIndices != 3)
        throw FormatError(path, "face " + std::to_string(f) + " has " +
                                    std::to_string(face.mNumIndices) +
                                    " vertices; only triangles are supported");
      for (int k = 0; k < 3; ++k) {
        if (face.mIndices[k] >= mesh->mNumVertices)
          throw FormatError(path, "face " + std::to_string(f) + ": vertex id out of range");
        s.F(f, k) = static_cast<int>(v0 + face.mIndices[k]);
      }
      if (s.F(f, 0) == s.F(f, 1) || s.F(f, 1) == s.F(f, 2) || s.F(f, 0) == s.F(f, 2))
        throw FormatError(path, "face " + std::to_string(f) + " repeats a vertex");
    }
    v0 += mesh->mNumVertices;
  }
  return s;
}

namespace {

/// A scene of one mesh holding `s`, owned by the aiScene (its destructor frees it all).
std::unique_ptr<aiScene> make_scene(const SurfaceMesh& s) {
  auto scene = std::make_unique<aiScene>();
  scene->mRootNode = new aiNode();
  scene->mRootNode->mNumMeshes = 1;
  scene->mRootNode->mMeshes = new unsigned[1]{0};
  scene->mNumMaterials = 1;
  scene->mMaterials = new aiMaterial*[1]{new aiMaterial()};
  scene->mNumMeshes = 1;
  scene->mMeshes = new aiMesh*[1]{new aiMesh()};
  aiMesh* m = scene->mMeshes[0];
  m->mMaterialIndex = 0;
  m->mPrimitiveTypes = aiPrimitiveType_TRIANGLE;
  m->mNumVertices = static_cast<unsigned>(s.V.rows());
  m->mVertices = new aiVector3D[m->mNumVertices];
  for (Eigen::Index i = 0; i < s.V.rows(); ++i)
    m->mVertices[i] = aiVector3D(static_cast<ai_real>(s.V(i, 0)), static_cast<ai_real>(s.V(i, 1)),
                                 static_cast<ai_real>(s.V(i, 2)));
  m->mNumFaces = static_cast<unsigned>(s.F.rows());
  m->mFaces = new aiFace[m->mNumFaces];
  for (Eigen::Index f = 0; f < s.F.rows(); ++f) {
    aiFace& face = m->mFaces[f];
    face.mNumIndices = 3;
    face.mIndices = new unsigned[3];
    for (int k = 0; k < 3; ++k) face.mIndices[k] = static_cast<unsigned>(s.F(f, k));
  }
  return scene;
}

/// OFF by hand: "OFF", "#V #F 0", the points, then "3 a b c" per triangle.
void write_off(std::ostream& os, const SurfaceMesh& s) {
  TextWriter w(os);
  w << "OFF\n" << static_cast<long long>(s.V.rows()) << ' ' << static_cast<long long>(s.F.rows()) << " 0\n";
  for (Eigen::Index i = 0; i < s.V.rows(); ++i) w << s.V(i, 0) << ' ' << s.V(i, 1) << ' ' << s.V(i, 2) << '\n';
  for (Eigen::Index f = 0; f < s.F.rows(); ++f) w << "3 " << s.F(f, 0) << ' ' << s.F(f, 1) << ' ' << s.F(f, 2) << '\n';
}

} // namespace

void write_assimp(std::ostream& os, const std::string& ext, const SurfaceMesh& mesh,
                  const WriteOptions& options) {
  std::string id;
  if (ext == "stl") id = options.binary ? "stlb" : "stl";
  else if (ext == "ply") id = options.binary ? "plyb" : "ply";
  else if (ext == "obj") id = "objnomtl"; // no .mtl blob: we have no materials
  else if (ext == "off") return write_off(os, mesh); // assimp 5.2 has no OFF exporter
  else throw UsageError("unknown surface format '." + ext + "' for assimp (stl, obj, ply, off)");
  for (Eigen::Index i = 0; i < mesh.V.rows(); ++i)
    for (int k = 0; k < 3; ++k)
      if (!(std::fabs(mesh.V(i, k)) <= static_cast<double>(FLT_MAX)))
        throw UsageError("point " + std::to_string(i) + " does not fit a float32 (." + ext + ")");
  const auto scene = make_scene(mesh);
  Assimp::Exporter exporter;
  const aiExportDataBlob* blob = exporter.ExportToBlob(scene.get(), id);
  if (!blob) throw IoError(std::string("assimp could not export ") + id + ": " + exporter.GetErrorString());
  // The first blob is the file itself (an OBJ exporter would add the .mtl as a next blob).
  os.write(static_cast<const char*>(blob->data), static_cast<std::streamsize>(blob->size));
}

} // namespace ecgtwin::io
