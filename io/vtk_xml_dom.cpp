#include "io/vtk_xml_dom.h"

#include <cstring>

namespace ecgtwin::io::vtk {
namespace {

inline bool is_space(char c) { return c == ' ' || c == '\n' || c == '\r' || c == '\t'; }
inline bool is_name_char(char c) {
  return !is_space(c) && c != '=' && c != '/' && c != '>' && c != '<' && c != '"' &&
         c != '\'';
}

std::string decode_entities(const Where& w, size_t pos, std::string_view v) {
  if (v.find('&') == std::string_view::npos) return std::string(v);
  std::string out;
  for (size_t i = 0; i < v.size(); ++i) {
    if (v[i] != '&') {
      out += v[i];
      continue;
    }
    const size_t semi = v.find(';', i);
    if (semi == std::string_view::npos) w.fail_at(pos, "bad entity in attribute value");
    const std::string_view e = v.substr(i + 1, semi - i - 1);
    if (e == "amp") out += '&';
    else if (e == "lt") out += '<';
    else if (e == "gt") out += '>';
    else if (e == "quot") out += '"';
    else if (e == "apos") out += '\'';
    else if (!e.empty() && e[0] == '#') {
      long code = 0;
      const bool hex = e.size() > 1 && (e[1] == 'x' || e[1] == 'X');
      for (size_t k = hex ? 2 : 1; k < e.size(); ++k) {
        const char c = e[k];
        int d = (c >= '0' && c <= '9') ? c - '0' : -1;
        if (hex && d < 0 && ((c | 32) >= 'a' && (c | 32) <= 'f')) d = (c | 32) - 'a' + 10;
        if (d < 0 || code > 0x10FFFF) w.fail_at(pos, "bad character reference &" + std::string(e) + ";");
        code = code * (hex ? 16 : 10) + d;
      }
      if (code < 0x80) {
        out += char(code);
      } else if (code < 0x800) {
        out += char(0xC0 | (code >> 6));
        out += char(0x80 | (code & 0x3F));
      } else if (code < 0x10000) {
        out += char(0xE0 | (code >> 12));
        out += char(0x80 | ((code >> 6) & 0x3F));
        out += char(0x80 | (code & 0x3F));
      } else {
        out += char(0xF0 | (code >> 18));
        out += char(0x80 | ((code >> 12) & 0x3F));
        out += char(0x80 | ((code >> 6) & 0x3F));
        out += char(0x80 | (code & 0x3F));
      }
    } else {
      w.fail_at(pos, "unknown entity &" + std::string(e) + ";");
    }
    i = semi;
  }
  return out;
}

// The parser's state: the document so far, the elements still open, the position.
class XmlParser {
public:
  explicit XmlParser(const Where& w) : w_(w), d_(w.data) {}

  XmlDoc parse() {
    if (d_.substr(0, 3) == "\xEF\xBB\xBF") p_ = 3;
    while (p_ < d_.size()) {
      const size_t lt = d_.find('<', p_);
      add_text(lt == std::string_view::npos ? d_.size() : lt);
      if (lt == std::string_view::npos) break;
      p_ = lt;
      if (skip_markup()) continue;
      const Next next = d_.compare(p_, 2, "</") == 0 ? end_tag() : start_tag();
      if (next == Next::appended) return std::move(doc_);
      if (next == Next::root_closed) break; // anything after the root is ignored
    }
    if (doc_.elements.empty()) w_.fail_at(size_t(0), "no XML element (empty or not a VTK XML file)");
    if (!open_.empty())
      w_.fail_at(d_.size(), "unexpected end of file: <" + std::string(doc_.elements[size_t(open_.back())].name) +
                                "> is not closed (truncated file?)");
    return std::move(doc_);
  }

private:
  enum class Next { more, root_closed, appended };

  size_t find(std::string_view what, size_t from, const char* construct) const {
    const size_t q = d_.find(what, from);
    if (q == std::string_view::npos) w_.fail_at(from, std::string("unterminated ") + construct);
    return q;
  }

  // Character data from p_ to `end`: the open element's text; outside the root only blanks.
  void add_text(size_t end) {
    if (end <= p_) return;
    const std::string_view t = d_.substr(p_, end - p_);
    if (open_.empty()) {
      for (char c : t)
        if (!is_space(c)) w_.fail_at(p_, "text outside the root element (not a VTK XML file?)");
    } else {
      doc_.elements[size_t(open_.back())].text.push_back(t);
    }
  }

  // A comment, CDATA section, processing instruction or declaration at p_: skipped (CDATA
  // kept as text). False when p_ starts a tag.
  bool skip_markup() {
    if (d_.compare(p_, 4, "<!--") == 0) {
      p_ = find("-->", p_ + 4, "comment") + 3;
    } else if (d_.compare(p_, 9, "<![CDATA[") == 0) {
      const size_t q = find("]]>", p_ + 9, "CDATA section");
      if (open_.empty()) w_.fail_at(p_, "CDATA outside the root element");
      doc_.elements[size_t(open_.back())].text.push_back(d_.substr(p_ + 9, q - p_ - 9));
      p_ = q + 3;
    } else if (d_.compare(p_, 2, "<?") == 0) {
      p_ = find("?>", p_ + 2, "processing instruction") + 2;
    } else if (d_.compare(p_, 2, "<!") == 0) {
      p_ = find(">", p_ + 2, "declaration") + 1;
    } else {
      return false;
    }
    return true;
  }

  size_t skip_space(size_t q) const {
    while (q < d_.size() && is_space(d_[q])) ++q;
    return q;
  }
  size_t skip_name(size_t q) const {
    while (q < d_.size() && is_name_char(d_[q])) ++q;
    return q;
  }

  Next end_tag() {
    size_t q = skip_name(p_ + 2);
    const std::string_view name = d_.substr(p_ + 2, q - p_ - 2);
    q = skip_space(q);
    if (q >= d_.size()) w_.fail_at(p_, "unexpected end of file in </" + std::string(name) + " (truncated file?)");
    if (d_[q] != '>') w_.fail_at(p_, "malformed end tag </" + std::string(name));
    if (open_.empty()) w_.fail_at(p_, "end tag </" + std::string(name) + "> without a start tag");
    const std::string_view top = doc_.elements[size_t(open_.back())].name;
    if (name != top)
      w_.fail_at(p_, "end tag </" + std::string(name) + "> does not match <" + std::string(top) + ">");
    open_.pop_back();
    p_ = q + 1;
    return open_.empty() ? Next::root_closed : Next::more;
  }

  // The attributes of element e from q up to its '>' or '/>'; returns the position after it.
  size_t attributes(XmlElement& e, size_t q, bool& self_closing) const {
    for (;;) {
      q = skip_space(q);
      if (q >= d_.size()) w_.fail_at(p_, "unexpected end of file in <" + std::string(e.name) + "> (truncated file?)");
      if (d_[q] == '>') return q + 1;
      if (d_[q] == '/' && q + 1 < d_.size() && d_[q + 1] == '>') {
        self_closing = true;
        return q + 2;
      }
      const size_t k0 = q;
      q = skip_name(q);
      const std::string_view key = d_.substr(k0, q - k0);
      q = skip_space(q);
      if (key.empty() || q >= d_.size() || d_[q] != '=')
        w_.fail_at(p_, "malformed attribute in <" + std::string(e.name) + ">");
      q = skip_space(q + 1);
      if (q >= d_.size() || (d_[q] != '"' && d_[q] != '\''))
        w_.fail_at(p_, "attribute " + std::string(key) + " of <" + std::string(e.name) + "> has no quoted value");
      const char quote = d_[q];
      const size_t v0 = ++q;
      const size_t v1 = d_.find(quote, v0);
      if (v1 == std::string_view::npos)
        w_.fail_at(p_, "unterminated attribute value in <" + std::string(e.name) + "> (truncated file?)");
      e.attrs.emplace_back(key, decode_entities(w_, p_, d_.substr(v0, v1 - v0)));
      q = v1 + 1;
    }
  }

  Next start_tag() {
    if (open_.empty() && !doc_.elements.empty()) w_.fail_at(p_, "a second root element (not a VTK XML file?)");
    if (open_.size() > 64) w_.fail_at(p_, "elements nested more than 64 deep");
    XmlElement e;
    e.pos = p_;
    const size_t q = skip_name(p_ + 1);
    e.name = d_.substr(p_ + 1, q - p_ - 1);
    if (e.name.empty()) w_.fail_at(p_, "malformed tag ('<' not followed by a name)");
    bool self_closing = false;
    const size_t after = attributes(e, q, self_closing);
    const int id = int(doc_.elements.size());
    if (!open_.empty()) {
      e.parent = open_.back();
      doc_.elements[size_t(e.parent)].children.push_back(id);
    }
    const bool appended = e.name == "AppendedData" && !self_closing;
    if (appended) {
      const std::string* enc = e.attr("encoding");
      doc_.appended_encoding = enc ? *enc : "";
      doc_.appended_pos = p_;
    }
    doc_.elements.push_back(std::move(e));
    p_ = after;
    if (appended) {
      appended_data();
      return Next::appended;
    }
    if (!self_closing) open_.push_back(id);
    else if (open_.empty()) return Next::root_closed;
    return Next::more;
  }

  // After <AppendedData ...>: the '_' that starts the data, and the closing tags at the end
  // of the file. Raw bytes follow, not parsed as XML; the file must still end with the
  // closing tags, or a file cut short (up to the data) would read as valid.
  void appended_data() {
    p_ = skip_space(p_);
    if (p_ >= d_.size() || d_[p_] != '_') w_.fail_at(doc_.appended_pos, "AppendedData does not start with '_'");
    doc_.appended = p_ + 1;
    size_t end = d_.size();
    for (const std::string_view tag : {std::string_view("</VTKFile>"), std::string_view("</AppendedData>")}) {
      while (end > doc_.appended && is_space(d_[end - 1])) --end;
      if (end < doc_.appended + tag.size() || d_.substr(end - tag.size(), tag.size()) != tag)
        w_.fail_at(d_.size(), "file does not end with " + std::string(tag) + " (truncated file?)");
      end -= tag.size();
    }
  }

  const Where& w_;
  const std::string_view d_;
  XmlDoc doc_;
  std::vector<int> open_;
  size_t p_ = 0;
};

} // namespace

const std::string* XmlElement::attr(std::string_view key) const {
  for (const auto& [k, v] : attrs)
    if (k == key) return &v;
  return nullptr;
}

std::vector<int> XmlDoc::children(int e, std::string_view name) const {
  std::vector<int> out;
  for (int c : elements[size_t(e)].children)
    if (elements[size_t(c)].name == name) out.push_back(c);
  return out;
}

XmlDoc parse_xml(const Where& w) { return XmlParser(w).parse(); }

std::string xml_escape(std::string_view s) {
  std::string out;
  for (char c : s) {
    switch (c) {
    case '&': out += "&amp;"; break;
    case '<': out += "&lt;"; break;
    case '>': out += "&gt;"; break;
    case '"': out += "&quot;"; break;
    default: out += c;
    }
  }
  return out;
}

} // namespace ecgtwin::io::vtk
