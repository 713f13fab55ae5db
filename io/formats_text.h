#pragma once
/// Helpers shared by the text mesh formats (openCARP, Gmsh, MEDIT, .vtx): a tokenizer over
/// a whole file in memory that knows its line number, so every error is "file:line: ...",
/// and a buffered writer of numbers that round-trip exactly (shortest representation).
#include <cstdint>
#include <ostream>
#include <string>
#include <string_view>

namespace ecgtwin::io {

class TextScanner {
public:
  /// `data` must outlive the scanner. `comment` starts a comment running to the end of
  /// the line ('\0' = no comments).
  TextScanner(std::string path, std::string_view data, char comment = '\0');

  /// Skips blanks, newlines and comments; true if nothing but those is left.
  bool at_end();
  /// Skips blanks (not newlines) and comments; true at a newline or the end of the data.
  bool at_eol();
  /// The next whitespace-separated token (a "quoted string" is one token, quotes kept).
  /// Throws "expected <what>, got end of file" at the end.
  std::string_view token(const char* what);
  /// Integer token in [lo, hi]; throws naming `what` otherwise.
  long long integer(const char* what, long long lo = INT64_MIN, long long hi = INT64_MAX);
  /// A finite real number; "nan"/"inf" are refused naming `what`.
  double real(const char* what);
  /// Skips to just after the next newline.
  void skip_line();

  long line() const { return line_; }
  const std::string& path() const { return path_; }
  size_t pos() const { return pos_; }
  size_t size() const { return data_.size(); }
  size_t remaining() const { return data_.size() - pos_; }
  std::string_view data() const { return data_; }
  /// Moves forward to byte `pos` (e.g. after a binary block), counting newlines on the way.
  void seek_forward(size_t pos);

  /// Throws FormatError("path:line: message").
  [[noreturn]] void fail(const std::string& message) const;
  /// Throws unless `count` records of at least `min_bytes` each fit in what is left: a
  /// file never makes us allocate more than its own size justifies.
  void check_count(long long count, size_t min_bytes, const char* what) const;

private:
  void skip_blanks(bool newlines);
  std::string path_;
  std::string_view data_;
  size_t pos_ = 0;
  long line_ = 1;
  char comment_;
};

/// Buffered writer to a stream: numbers through std::to_chars (shortest exact form).
class TextWriter {
public:
  explicit TextWriter(std::ostream& os) : os_(os) { buf_.reserve(1 << 16); }
  ~TextWriter() { flush(); }
  TextWriter(const TextWriter&) = delete;
  TextWriter& operator=(const TextWriter&) = delete;

  TextWriter& operator<<(std::string_view s);
  TextWriter& operator<<(char c);
  TextWriter& operator<<(double v);
  TextWriter& operator<<(long long v);
  TextWriter& operator<<(int v) { return *this << static_cast<long long>(v); }
  TextWriter& operator<<(long v) { return *this << static_cast<long long>(v); }
  TextWriter& operator<<(unsigned long v) { return *this << static_cast<long long>(v); }
  /// Raw bytes (for the binary blocks of mixed formats such as Gmsh binary).
  void bytes(const void* p, size_t n);
  void flush();

private:
  void maybe_flush() {
    if (buf_.size() > (1u << 16)) flush();
  }
  std::ostream& os_;
  std::string buf_;
};

/// "" if the `n` ids of a cell are in [0, num_points) and distinct, else what is wrong
/// ("point id 12 out of range [0, 10)", "repeated point id 3").
std::string cell_problem(const long long* ids, int n, long long num_points);

/// A token as it may appear in a one-line message: quoted, at most 40 characters,
/// control and non-ASCII bytes replaced by '?'.
std::string printable(std::string_view token);

/// Lower-case copy of a keyword (MEDIT keywords are case insensitive).
std::string lower(std::string_view s);

} // namespace ecgtwin::io
