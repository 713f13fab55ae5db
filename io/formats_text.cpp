#include "io/formats_text.h"

#include "core/errors.h"

#include <algorithm>
#include <charconv>
#include <cmath>

namespace ecgtwin::io {

TextScanner::TextScanner(std::string path, std::string_view data, char comment)
    : path_(std::move(path)), data_(data), comment_(comment) {}

void TextScanner::skip_blanks(bool newlines) {
  while (pos_ < data_.size()) {
    const char c = data_[pos_];
    if (c == '\n') {
      if (!newlines) return;
      ++line_;
      ++pos_;
    } else if (c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v') {
      ++pos_;
    } else if (comment_ != '\0' && c == comment_) {
      while (pos_ < data_.size() && data_[pos_] != '\n') ++pos_;
    } else {
      return;
    }
  }
}

bool TextScanner::at_end() {
  skip_blanks(true);
  return pos_ >= data_.size();
}

bool TextScanner::at_eol() {
  skip_blanks(false);
  return pos_ >= data_.size() || data_[pos_] == '\n';
}

std::string_view TextScanner::token(const char* what) {
  skip_blanks(true);
  if (pos_ >= data_.size()) fail(std::string("expected ") + what + ", got end of file");
  const size_t start = pos_;
  if (data_[pos_] == '"') {
    const size_t close = data_.find_first_of("\"\n", pos_ + 1);
    if (close == std::string_view::npos || data_[close] != '"')
      fail(std::string("unterminated quoted string in ") + what);
    pos_ = close + 1;
    return data_.substr(start, pos_ - start);
  }
  while (pos_ < data_.size()) {
    const char c = data_[pos_];
    if (c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\f' || c == '\v') break;
    if (comment_ != '\0' && c == comment_) break;
    ++pos_;
  }
  return data_.substr(start, pos_ - start);
}

std::string printable(std::string_view t) {
  std::string s(t.substr(0, 40));
  for (char& c : s)
    if (static_cast<unsigned char>(c) < 32 || static_cast<unsigned char>(c) > 126) c = '?';
  return "'" + s + (t.size() > 40 ? "...'" : "'");
}

long long TextScanner::integer(const char* what, long long lo, long long hi) {
  const std::string_view t = token(what);
  long long v = 0;
  const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
  if (ec != std::errc() || end != t.data() + t.size())
    fail(std::string("expected ") + what + " (an integer), got " + printable(t));
  if (v < lo || v > hi)
    fail(std::string(what) + " " + std::to_string(v) + " out of range [" + std::to_string(lo) +
         ", " + std::to_string(hi) + "]");
  return v;
}

double TextScanner::real(const char* what) {
  const std::string_view t = token(what);
  double v = 0;
  const char* b = t.data();
  if (!t.empty() && *b == '+') ++b; // from_chars refuses a leading '+'
  const auto [end, ec] = std::from_chars(b, t.data() + t.size(), v);
  if ((ec != std::errc() && ec != std::errc::result_out_of_range) || end != t.data() + t.size())
    fail(std::string("expected ") + what + " (a number), got " + printable(t));
  if (ec == std::errc::result_out_of_range || !std::isfinite(v))
    fail(std::string(what) + " is not a finite number: " + printable(t));
  return v;
}

void TextScanner::skip_line() {
  while (pos_ < data_.size() && data_[pos_] != '\n') ++pos_;
  if (pos_ < data_.size()) {
    ++pos_;
    ++line_;
  }
}

void TextScanner::seek_forward(size_t pos) {
  pos = std::min(pos, data_.size());
  if (pos <= pos_) return;
  line_ += static_cast<long>(std::count(data_.begin() + pos_, data_.begin() + pos, '\n'));
  pos_ = pos;
}

void TextScanner::fail(const std::string& message) const {
  throw FormatError(path_, line_, message);
}

void TextScanner::check_count(long long count, size_t min_bytes, const char* what) const {
  if (count < 0) fail(std::string("negative ") + what + " count " + std::to_string(count));
  if (static_cast<unsigned long long>(count) > remaining() / std::max<size_t>(min_bytes, 1))
    fail(std::string(what) + " count " + std::to_string(count) +
         " is larger than the rest of the file can hold (" + std::to_string(remaining()) +
         " bytes)");
}

TextWriter& TextWriter::operator<<(std::string_view s) {
  buf_.append(s);
  maybe_flush();
  return *this;
}

TextWriter& TextWriter::operator<<(char c) {
  buf_.push_back(c);
  return *this;
}

TextWriter& TextWriter::operator<<(double v) {
  char tmp[32];
  const auto r = std::to_chars(tmp, tmp + sizeof tmp, v);
  buf_.append(tmp, r.ptr);
  maybe_flush();
  return *this;
}

TextWriter& TextWriter::operator<<(long long v) {
  char tmp[24];
  const auto r = std::to_chars(tmp, tmp + sizeof tmp, v);
  buf_.append(tmp, r.ptr);
  maybe_flush();
  return *this;
}

void TextWriter::bytes(const void* p, size_t n) {
  buf_.append(static_cast<const char*>(p), n);
  maybe_flush();
}

void TextWriter::flush() {
  if (!buf_.empty()) os_.write(buf_.data(), static_cast<std::streamsize>(buf_.size()));
  buf_.clear();
}

std::string cell_problem(const long long* ids, int n, long long num_points) {
  for (int i = 0; i < n; ++i) {
    if (ids[i] < 0 || ids[i] >= num_points)
      return "point id " + std::to_string(ids[i]) + " out of range [0, " +
             std::to_string(num_points) + ")";
    for (int j = 0; j < i; ++j)
      if (ids[j] == ids[i]) return "repeated point id " + std::to_string(ids[i]);
  }
  return "";
}

std::string lower(std::string_view s) {
  std::string r(s);
  for (char& c : r) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return r;
}

} // namespace ecgtwin::io
