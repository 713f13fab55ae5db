#include "io/vtk_xml_codec.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <zlib.h>

#include <algorithm>
#include <array>
#include <charconv>
#include <cstring>
#include <memory>

namespace ecgtwin::io::vtk {
namespace {

constexpr size_t kBlock = 32768; // VTK's default compression block size
// zlib level 1: on mesh data (ids, coordinates) it compresses within 1% of level 6 and
// up to 14 times faster (integer arrays), see docs/io_vtk.md.
constexpr int kLevel = 1;

// A growable buffer that is not zero-filled (decoded data overwrite every byte).
struct Scratch {
  std::unique_ptr<char[]> p;
  size_t cap = 0;
  char* get(size_t n) {
    if (n > cap) p.reset(new char[n]), cap = n;
    return p.get();
  }
};

// Bytes of an array payload: raw bytes of the file, or base64 text decoded on the fly.
// Base64 is decoded quad by quad and a padded quad may be followed by more quads: VTK
// and meshio encode the header and the data either as one stream or as two.
class Source {
public:
  Source(const Where& w, const char* p, const char* end, bool base64)
      : w_(w), p_(p), end_(end), base64_(base64) {}

  /// The next n bytes (a view into the file, or into `scratch`); nullptr when the data
  /// ends first.
  const char* take(size_t n, Scratch& scratch) {
    if (!base64_) {
      if (n > size_t(end_ - p_)) return nullptr;
      const char* r = p_;
      p_ += n;
      return r;
    }
    if (n > (size_t(end_ - p_) / 4 + 1) * 3 + pending_n_) return nullptr;
    char* dst = scratch.get(n);
    return decode(n, dst) ? dst : nullptr;
  }
  const char* pos() const { return p_; }

private:
  bool decode(size_t n, char* dst) {
    size_t k = 0;
    while (k < n && pending_i_ < pending_n_) dst[k++] = pending_[pending_i_++];
    unsigned char q[4];
    while (k < n) {
      int got = 0, pad = 0;
      while (got < 4) {
        if (p_ == end_) return false;
        const unsigned char c = static_cast<unsigned char>(*p_);
        const int v = table()[c];
        if (v == kSpace) { ++p_; continue; }
        if (v == kPad) {
          if (got < 2) w_.fail_at(p_, "bad base64 padding");
          ++pad;
          q[got++] = 0;
        } else if (v < 0 || pad) {
          w_.fail_at(p_, "invalid base64 character '" + std::string(1, char(c)) + "'");
        } else {
          q[got++] = static_cast<unsigned char>(v);
        }
        ++p_;
      }
      const char b[3] = {char((q[0] << 2) | (q[1] >> 4)), char((q[1] << 4) | (q[2] >> 2)),
                         char((q[2] << 6) | q[3])};
      const int nb = 3 - pad;
      int i = 0;
      for (; i < nb && k < n; ++i) dst[k++] = b[i];
      pending_n_ = 0;
      pending_i_ = 0;
      for (; i < nb; ++i) pending_[pending_n_++] = b[i];
    }
    return true;
  }
  static constexpr int kSpace = -2, kPad = -3;
  static const int* table() {
    static const auto t = [] {
      std::array<int, 256> a{};
      a.fill(-1);
      const char* abc = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
      for (int i = 0; i < 64; ++i) a[size_t(static_cast<unsigned char>(abc[i]))] = i;
      a[' '] = a['\n'] = a['\r'] = a['\t'] = kSpace;
      a['='] = kPad;
      return a;
    }();
    return t.data();
  }

  const Where& w_;
  const char* p_;
  const char* end_;
  bool base64_;
  char pending_[3] = {};
  int pending_n_ = 0, pending_i_ = 0;
};

bool blank(std::string_view t) {
  for (char c : t)
    if (c != ' ' && c != '\n' && c != '\r' && c != '\t') return false;
  return true;
}

// The one non-blank text segment of an element (inline data), or an empty view.
std::string_view inline_text(const XmlContext& c, const ArrayRef& a, std::string& joined) {
  std::vector<std::string_view> parts;
  for (auto t : c.doc.elements[size_t(a.elem)].text)
    if (!blank(t)) parts.push_back(t);
  if (parts.size() == 1) return parts[0];
  joined.clear();
  for (auto t : parts) (joined += t) += ' ';
  return joined;
}

// One DataArray being read: its element, and the errors that name it at its line.
struct ArrayReading {
  const XmlContext& c;
  const ArrayRef& a;
  const XmlElement& e;
  std::string what;
  ArrayReading(const XmlContext& context, const ArrayRef& array)
      : c(context), a(array), e(context.doc.elements[size_t(array.elem)]), what("DataArray '" + array.name + "'") {}
  [[noreturn]] void fail(const std::string& m) const { c.w.fail_at(e.pos, what + ": " + m); }
  std::string values(size_t n) const { return std::to_string(n) + " " + scalar_xml_name(a.type); }
};

template <class Out>
void read_ascii(const ArrayReading& r, size_t n, Out* out) {
  std::string joined;
  const std::string_view t = inline_text(r.c, r.a, joined);
  const char* p = t.data();
  if (!joined.empty()) { // text split by comments or child elements: lines approximate
    Where w2{r.c.w.file, joined};
    try {
      parse_ascii(w2, p, p + t.size(), n, r.a.type, out, r.what.c_str());
    } catch (const FormatError&) {
      r.fail("bad ASCII data (expected " + r.values(n) + " values)");
    }
    return;
  }
  const char* end = parse_ascii(r.c.w, p, p + t.size(), n, r.a.type, out, r.what.c_str());
  if (!blank(std::string_view(end, size_t(p + t.size() - end))))
    r.c.w.fail_at(end, r.what + ": more than the expected " + std::to_string(n) + " values");
}

// The bytes of a binary array: inline base64 text (kept in `joined` when it is split), or
// the appended data from the array's offset to the end of the file.
struct Payload {
  const char* begin = nullptr;
  const char* end = nullptr;
  bool base64 = false;
};

Payload appended_payload(const ArrayReading& r) {
  const XmlContext& c = r.c;
  if (c.doc.appended == std::string_view::npos) r.fail("format=\"appended\" but no <AppendedData>");
  const std::string* off = r.e.attr("offset");
  unsigned long long o = 0;
  if (!off || std::from_chars(off->data(), off->data() + off->size(), o).ec != std::errc())
    r.fail("appended array without a valid offset attribute");
  const std::string& enc = c.doc.appended_encoding;
  if (enc != "raw" && enc != "base64")
    c.w.fail_at(c.doc.appended_pos, "AppendedData encoding \"" + enc + "\" (expected raw or base64)");
  const size_t avail = c.w.data.size() - c.doc.appended;
  if (o > avail) r.fail("offset " + std::to_string(o) + " is past the end of the file (truncated?)");
  return {c.w.data.data() + c.doc.appended + o, c.w.data.data() + c.w.data.size(), enc == "base64"};
}

Payload payload_of(const ArrayReading& r, const std::string& format, std::string& joined) {
  if (format == "appended") return appended_payload(r);
  if (format != "binary") r.fail("unknown format \"" + format + "\"");
  const std::string_view t = inline_text(r.c, r.a, joined);
  return {t.data(), t.data() + t.size(), true};
}

// A binary payload being consumed: the header words (UInt32 or UInt64) and the data.
struct BinaryReading {
  const ArrayReading& r;
  Payload payload;
  Source src;
  Scratch scratch;
  size_t word_size;
  BinaryReading(const ArrayReading& reading, const Payload& p)
      : r(reading), payload(p), src(reading.c.w, p.begin, p.end, p.base64),
        word_size(reading.c.settings.header64 ? 8 : 4) {}

  std::vector<uint64_t> words(size_t count, const char* name) {
    const char* b = src.take(count * word_size, scratch);
    if (!b) r.fail(std::string("truncated ") + name);
    std::vector<int64_t> v(count);
    convert_binary(b, count, r.c.settings.header64 ? Scalar::UInt64 : Scalar::UInt32, r.c.settings.big_endian,
                   v.data());
    return std::vector<uint64_t>(v.begin(), v.end());
  }
  size_t payload_size() const { return size_t(payload.end - payload.begin); }
};

template <class Out>
void read_uncompressed(BinaryReading& b, size_t n, Out* out) {
  const ArrayReading& r = b.r;
  const size_t expected = n * scalar_size(r.a.type);
  const uint64_t nbytes = b.words(1, "header")[0];
  if (nbytes != expected)
    r.fail("header says " + std::to_string(nbytes) + " bytes, expected " + std::to_string(expected) + " (" +
           r.values(n) + ")");
  const char* data = b.src.take(expected, b.scratch);
  if (!data) r.fail("truncated data (" + std::to_string(expected) + " bytes expected)");
  convert_binary(data, n, r.a.type, r.c.settings.big_endian, out);
}

// The vtkZLibDataCompressor header: block count, block size, last block's size, then the
// compressed size of every block; checked against the expected bytes before any inflating.
struct BlockTable {
  uint64_t count = 0, size = 0, last_size = 0, total = 0;
  std::vector<uint64_t> csize, cstart; ///< compressed sizes, and their running sums
};

BlockTable read_block_table(BinaryReading& b, size_t expected, size_t n) {
  const ArrayReading& r = b.r;
  const auto h = b.words(3, "compression header");
  BlockTable t;
  t.count = h[0], t.size = h[1];
  const uint64_t last = h[2];
  if (t.count > b.payload_size() / b.word_size) r.fail("compression header claims " + std::to_string(t.count) + " blocks");
  t.csize = b.words(size_t(t.count), "compression header");
  t.last_size = last == 0 ? t.size : last;
  if (t.count > 0 && (t.size == 0 || t.size > (1ull << 32) || t.last_size > t.size))
    r.fail("bad compression block sizes (" + std::to_string(t.size) + ", " + std::to_string(last) + ")");
  const uint64_t usize = t.count == 0 ? 0 : (t.count - 1) * t.size + t.last_size;
  if (usize != expected)
    r.fail("compressed blocks hold " + std::to_string(usize) + " bytes, expected " + std::to_string(expected) + " (" +
           r.values(n) + ")");
  t.cstart.assign(size_t(t.count) + 1, 0);
  for (size_t i = 0; i < t.count; ++i) {
    if (t.csize[i] > b.payload_size()) r.fail("truncated compressed data");
    t.cstart[i + 1] = t.total += t.csize[i];
  }
  if (usize / 1100 > t.total + t.count) r.fail("compressed sizes are implausibly small (corrupt header)");
  return t;
}

template <class Out>
void read_compressed(BinaryReading& b, size_t n, Out* out) {
  const ArrayReading& r = b.r;
  const size_t vs = scalar_size(r.a.type), expected = n * vs;
  const BlockTable t = read_block_table(b, expected, n);
  const char* cdata = b.src.take(size_t(t.total), b.scratch);
  if (!cdata) r.fail("truncated compressed data (" + std::to_string(t.total) + " bytes expected)");
  std::vector<char> ok(size_t(t.count), 0);
  auto inflate = [&](size_t i, char* dst) {
    const uint64_t want = i + 1 == t.count ? t.last_size : t.size;
    uLongf len = uLongf(want);
    const int rc = uncompress(reinterpret_cast<Bytef*>(dst), &len,
                              reinterpret_cast<const Bytef*>(cdata + t.cstart[i]), uLong(t.csize[i]));
    ok[i] = rc == Z_OK && len == want;
    return size_t(want);
  };
  const bool big = r.c.settings.big_endian;
  if (t.size % vs == 0) {
    // Blocks hold whole values: inflate each into a small per-task buffer and convert it
    // straight into `out` (no full-size intermediate buffer to fault in).
    tbb::parallel_for(tbb::blocked_range<size_t>(0, size_t(t.count)), [&](const auto& range) {
      std::unique_ptr<char[]> buf(new char[size_t(std::min<uint64_t>(t.size, expected))]);
      for (size_t i = range.begin(); i < range.end(); ++i) {
        const size_t got = inflate(i, buf.get());
        if (ok[i]) convert_binary(buf.get(), got / vs, r.a.type, big, out + i * size_t(t.size / vs));
      }
    });
  } else {
    std::unique_ptr<char[]> raw(new char[expected]); // every byte is inflated
    tbb::parallel_for(size_t(0), size_t(t.count), [&](size_t i) { inflate(i, raw.get() + i * t.size); });
    for (size_t i = 0; i < t.count; ++i)
      if (!ok[i]) r.fail("zlib block " + std::to_string(i) + " of " + std::to_string(t.count) + " is corrupt");
    convert_binary(raw.get(), n, r.a.type, big, out);
  }
  for (size_t i = 0; i < t.count; ++i)
    if (!ok[i]) r.fail("zlib block " + std::to_string(i) + " of " + std::to_string(t.count) + " is corrupt");
}

template <class Out>
void read_any(const XmlContext& c, const ArrayRef& a, size_t n, Out* out) {
  const ArrayReading r(c, a);
  const std::string* fmt = r.e.attr("format");
  const std::string format = fmt ? *fmt : "ascii";
  if (format == "ascii") return read_ascii(r, n, out);
  std::string joined;
  BinaryReading b(r, payload_of(r, format, joined));
  if (c.settings.zlib) read_compressed(b, n, out);
  else read_uncompressed(b, n, out);
}

void put_le64(std::string& s, uint64_t v) {
  char b[8];
  std::memcpy(b, &v, 8);
  s.append(b, 8);
}

} // namespace

ArrayRef array_ref(const XmlContext& c, int e) {
  const XmlElement& el = c.doc.elements[size_t(e)];
  ArrayRef a;
  a.elem = e;
  const std::string* name = el.attr("Name");
  a.name = name ? *name : "";
  const std::string* type = el.attr("type");
  if (!type) c.w.fail_at(el.pos, "DataArray '" + a.name + "' has no type attribute");
  if (!scalar_from_xml(*type, a.type)) {
    if (*type == "String" || *type == "Bit") a.numeric = false;
    else c.w.fail_at(el.pos, "DataArray '" + a.name + "' has unknown type \"" + *type + "\"");
  }
  if (const std::string* nc = el.attr("NumberOfComponents")) {
    int v = 0;
    const auto r = std::from_chars(nc->data(), nc->data() + nc->size(), v);
    if (r.ec != std::errc() || r.ptr != nc->data() + nc->size() || v < 1 || v > 1024)
      c.w.fail_at(el.pos, "DataArray '" + a.name + "' has bad NumberOfComponents \"" + *nc + "\"");
    a.ncomp = v;
  }
  return a;
}

void check_fits(const XmlContext& c, const ArrayRef& a, size_t n) {
  const XmlElement& e = c.doc.elements[size_t(a.elem)];
  const std::string* fmt = e.attr("format");
  size_t room = 0; // bytes (or characters) that could hold the values
  if (fmt && *fmt == "appended") {
    room = c.doc.appended == std::string_view::npos ? 0 : c.w.data.size() - c.doc.appended;
  } else {
    for (auto t : e.text) room += t.size();
  }
  const size_t vs = scalar_size(a.type);
  size_t most;
  if (!fmt || *fmt == "ascii") most = room / 2 + 1;
  else most = (room / vs + 1) * (c.settings.zlib ? 1100 : 1);
  if (n > most)
    c.w.fail_at(e.pos, "DataArray '" + a.name + "': " + std::to_string(n) +
                           " values cannot fit in the data present (truncated file or bad count?)");
}

void read_values(const XmlContext& c, const ArrayRef& a, size_t n, double* out) { read_any(c, a, n, out); }
void read_values(const XmlContext& c, const ArrayRef& a, size_t n, int64_t* out) { read_any(c, a, n, out); }
void read_values(const XmlContext& c, const ArrayRef& a, size_t n, int* out) { read_any(c, a, n, out); }

size_t EncodedArray::size() const {
  size_t s = header.size() * 8;
  if (blocks.empty() && header.size() == 1) return s + size_t(header[0]);
  for (const auto& b : blocks) s += b.size();
  return s;
}

EncodedArray encode(const OutArray& a, bool zlib) {
  EncodedArray e;
  e.array = &a;
  const size_t vs = scalar_size(a.type);
  const size_t nbytes = a.n * vs;
  if (!zlib) {
    e.header = {nbytes};
    return e;
  }
  const size_t nb = (nbytes + kBlock - 1) / kBlock;
  e.blocks.resize(nb);
  const size_t per = kBlock / vs; // values per block (kBlock is a multiple of 8)
  tbb::parallel_for(size_t(0), nb, [&](size_t i) {
    const size_t first = i * per, count = std::min(per, a.n - first);
    std::string src(count * vs, '\0');
    a.fill(first, count, src.data());
    uLongf len = compressBound(uLong(src.size()));
    std::string dst(len, '\0');
    compress2(reinterpret_cast<Bytef*>(dst.data()), &len,
              reinterpret_cast<const Bytef*>(src.data()), uLong(src.size()), kLevel);
    dst.resize(len);
    e.blocks[i] = std::move(dst);
  });
  const size_t last = nbytes % kBlock;
  e.header = {nb, kBlock, last};
  for (const auto& b : e.blocks) e.header.push_back(b.size());
  return e;
}

void write_encoded(std::ostream& os, const EncodedArray& e) {
  std::string head;
  for (uint64_t v : e.header) put_le64(head, v);
  os.write(head.data(), std::streamsize(head.size()));
  if (!e.blocks.empty() || e.header.size() != 1) {
    for (const auto& b : e.blocks) os.write(b.data(), std::streamsize(b.size()));
    return;
  }
  const OutArray& a = *e.array;
  const size_t vs = scalar_size(a.type);
  const size_t chunk = (size_t(1) << 20) / vs;
  std::string buf(chunk * vs, '\0');
  for (size_t first = 0; first < a.n; first += chunk) {
    const size_t count = std::min(chunk, a.n - first);
    a.fill(first, count, buf.data());
    os.write(buf.data(), std::streamsize(count * vs));
  }
}

void write_ascii(std::ostream& os, const OutArray& a, int per_line) {
  const size_t vs = scalar_size(a.type);
  const size_t chunk = 4096;
  std::vector<double> d(chunk);
  std::vector<int64_t> iv(chunk);
  std::string buf(chunk * vs, '\0'), text;
  text.reserve(chunk * 26);
  for (size_t first = 0; first < a.n; first += chunk) {
    const size_t count = std::min(chunk, a.n - first);
    a.fill(first, count, buf.data());
    text.clear();
    char num[40];
    const bool fl = is_float(a.type);
    if (fl) convert_binary(buf.data(), count, a.type, false, d.data());
    else convert_binary(buf.data(), count, a.type, false, iv.data());
    for (size_t i = 0; i < count; ++i) {
      const auto r = fl ? std::to_chars(num, num + sizeof num, d[i])
                        : std::to_chars(num, num + sizeof num, iv[i]);
      text.append(num, r.ptr);
      text += ((first + i + 1) % size_t(per_line) == 0) ? '\n' : ' ';
    }
    os.write(text.data(), std::streamsize(text.size()));
  }
  if (a.n % size_t(per_line) != 0) os.put('\n');
}

} // namespace ecgtwin::io::vtk
