#pragma once
/// Decoding and encoding of VTK XML <DataArray> payloads:
///  - read: format="ascii"; format="binary" (inline base64); format="appended" with
///    AppendedData encoding="raw" or "base64"; each with a UInt32 or UInt64 header, with
///    or without vtkZLibDataCompressor blocks (decompressed in parallel), little- or
///    big-endian, any numeric type converted to double or int64.
///  - write: appended raw blocks (header UInt64, optional zlib in 32 KiB blocks compressed
///    in parallel; the bytes never depend on the thread count) and ASCII text.
#include "io/vtk_xml_dom.h"

#include <cstdint>
#include <functional>
#include <ostream>
#include <string>
#include <vector>

namespace ecgtwin::io::vtk {

/// File-wide settings from the <VTKFile> element.
struct XmlSettings {
  bool header64 = false;   ///< header_type="UInt64" (default UInt32)
  bool zlib = false;       ///< compressor="vtkZLibDataCompressor"
  bool big_endian = false; ///< byte_order="BigEndian"
};

/// One <DataArray> element.
struct ArrayRef {
  int elem = -1;
  std::string name;
  Scalar type = Scalar::Float64;
  bool numeric = true; ///< false for String/Bit arrays (skipped by the readers)
  int ncomp = 1;
};

struct XmlContext {
  const Where& w;
  const XmlDoc& doc;
  XmlSettings settings;
};

/// Reads the attributes of DataArray element `e`; throws on an unknown type or a bad
/// NumberOfComponents.
ArrayRef array_ref(const XmlContext& c, int e);

/// Throws unless array `a` can plausibly hold n values (text length, bytes left in the
/// file, zlib's best ratio): call before allocating n values, so a bad count in a small
/// file never causes a huge allocation.
void check_fits(const XmlContext& c, const ArrayRef& a, size_t n);

/// Decodes exactly n values of array `a` into out; throws FormatError at the array's
/// line when the payload is missing, truncated, of the wrong size or corrupt.
void read_values(const XmlContext& c, const ArrayRef& a, size_t n, double* out);
void read_values(const XmlContext& c, const ArrayRef& a, size_t n, int64_t* out);
/// int output: values outside int's range become INT_MIN.
void read_values(const XmlContext& c, const ArrayRef& a, size_t n, int* out);

/// An array to write: n values of `type`, produced in little-endian bytes by
/// fill(first, count, dst) (values [first, first+count)).
struct OutArray {
  std::string name;
  Scalar type = Scalar::Float64;
  int ncomp = 1;
  size_t n = 0; ///< number of values (tuples × components)
  std::function<void(size_t first, size_t count, char* dst)> fill;
};

/// The appended-data payload of one array: UInt64 header words then the (compressed)
/// bytes. For uncompressed arrays the bytes are produced while writing (no copy).
struct EncodedArray {
  const OutArray* array = nullptr;
  std::vector<uint64_t> header;    ///< [nbytes] or [nblocks, block, last, csize...]
  std::vector<std::string> blocks; ///< compressed blocks (empty when uncompressed)
  size_t size() const;             ///< header + payload bytes
};

/// Encodes for appended raw output; zlib blocks are compressed in parallel.
EncodedArray encode(const OutArray& a, bool zlib);
/// Writes the payload of `e` to os (header, then bytes).
void write_encoded(std::ostream& os, const EncodedArray& e);
/// Writes the array's values as ASCII text, `per_line` values per line.
void write_ascii(std::ostream& os, const OutArray& a, int per_line);

} // namespace ecgtwin::io::vtk
