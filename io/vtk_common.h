#pragma once
/// Helpers shared by the VTK XML (.vtu/.vtp) and legacy (.vtk) readers and writers:
/// scalar types, cell-type names, the array names that mean tags/fibres/sheets, error
/// positions (byte offset -> line), and fast ASCII number parsing (std::from_chars).
#include "core/errors.h"
#include "core/mesh.h"

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace ecgtwin::io::vtk {

/// Numeric element types of VTK data arrays.
enum class Scalar { Int8, UInt8, Int16, UInt16, Int32, UInt32, Int64, UInt64, Float32, Float64 };

/// Bytes per value.
size_t scalar_size(Scalar s);
bool is_float(Scalar s);
/// XML type names ("Int32", "Float64"; also the old "Char"/"Int"/"Float"... are not VTK).
bool scalar_from_xml(std::string_view name, Scalar& out);
const char* scalar_xml_name(Scalar s);
/// Legacy type names ("int", "double", "vtktypeint64", "vtkIdType" = 4-byte int, ...).
bool scalar_from_legacy(std::string_view name, Scalar& out);

/// "tetra", "triangle", "hexahedron", ... or "VTK cell type N".
std::string cell_type_name(long long type);
constexpr int kVtkTriangle = 5;
constexpr int kVtkTetra = 10;

/// Cell-array names read as tags, in order of preference (the first present wins):
/// tag, tags, elemTag, gmsh:physical, medit:ref, Material, CellEntityIds. For surfaces
/// "label" and "labels" come first.
const std::vector<std::string>& tag_names(bool surface);
/// "fibre", "fiber", "fibres", "fibers"; sheets: "sheet", "sheets".
const std::vector<std::string>& fibre_names();
const std::vector<std::string>& sheet_names();

/// Moves the tag (or surface label) array and, for volumes, the fibre and sheet arrays
/// out of the n-row cell arrays `cd` (the first name present wins). Tags must be
/// integers, fibres and sheets 3 finite components. Without a tag array a volume gets
/// tags 0 and a surface no labels. Returns "" or an error message naming the array.
std::string take_special(DataArrays& cd, size_t n, bool surface, Eigen::VectorXi& tags,
                         Vectors* fibre, Vectors* sheet);

/// Position of a byte in a file held in memory, for error messages.
struct Where {
  const std::string& file;
  std::string_view data; ///< the whole file
  /// 1-based line of byte `pos` (counts '\n' before it).
  long line_of(size_t pos) const;
  long line_of(const char* p) const { return line_of(size_t(p - data.data())); }
  [[noreturn]] void fail_at(size_t pos, const std::string& message) const;
  [[noreturn]] void fail_at(const char* p, const std::string& message) const {
    fail_at(size_t(p - data.data()), message);
  }
};

/// Parses exactly `n` whitespace-separated numbers of type `t` from [p, end) into out
/// (converted; Float32 values are rounded to float as VTK stores them). Returns the
/// position after the last number. On a bad or missing number throws through `w` at its
/// line, naming `what`.
const char* parse_ascii(const Where& w, const char* p, const char* end, size_t n, Scalar t,
                        double* out, const char* what);
const char* parse_ascii(const Where& w, const char* p, const char* end, size_t n, Scalar t,
                        int64_t* out, const char* what);
/// int output: integers outside int's range (and non-integers of float arrays) become
/// INT_MIN, which every id and tag check refuses.
const char* parse_ascii(const Where& w, const char* p, const char* end, size_t n, Scalar t,
                        int* out, const char* what);

/// Converts n values of type t from little- or big-endian bytes (unaligned) to out.
void convert_binary(const char* bytes, size_t n, Scalar t, bool big_endian, double* out);
void convert_binary(const char* bytes, size_t n, Scalar t, bool big_endian, int64_t* out);
void convert_binary(const char* bytes, size_t n, Scalar t, bool big_endian, int* out);

/// A whole file in memory, read-only: mapped (no copy; the page cache is used as is) when
/// it is a regular non-empty file, else read with ecgtwin::read_file. Throws IoError
/// naming the file when it cannot be read.
class FileBytes {
public:
  explicit FileBytes(const std::string& path);
  ~FileBytes();
  FileBytes(const FileBytes&) = delete;
  FileBytes& operator=(const FileBytes&) = delete;
  std::string_view view() const { return view_; }

private:
  void* map_ = nullptr;
  size_t map_size_ = 0;
  std::string copy_;
  std::string_view view_;
};

/// Index of the first non-finite value in [v, v+n), or n.
size_t first_non_finite(const double* v, size_t n);

/// Copies integer-valued doubles into ints; returns the index of the first value that is
/// not an integer in int range, or n.
size_t to_ints(const double* v, size_t n, int* out);

} // namespace ecgtwin::io::vtk
