#include "geometry/io/vtk_xml_dom.h"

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

XmlDoc parse_xml(const Where& w) {
  const std::string_view d = w.data;
  XmlDoc doc;
  std::vector<int> open;
  size_t p = 0;
  if (d.substr(0, 3) == "\xEF\xBB\xBF") p = 3;
  auto find = [&](std::string_view what, size_t from, const char* construct) {
    const size_t q = d.find(what, from);
    if (q == std::string_view::npos) w.fail_at(from, std::string("unterminated ") + construct);
    return q;
  };
  while (p < d.size()) {
    const size_t lt = d.find('<', p);
    const size_t text_end = lt == std::string_view::npos ? d.size() : lt;
    if (text_end > p) {
      const std::string_view t = d.substr(p, text_end - p);
      if (open.empty()) {
        for (char c : t)
          if (!is_space(c)) w.fail_at(p, "text outside the root element (not a VTK XML file?)");
      } else {
        doc.elements[size_t(open.back())].text.push_back(t);
      }
    }
    if (lt == std::string_view::npos) break;
    p = lt;
    if (d.compare(p, 4, "<!--") == 0) {
      p = find("-->", p + 4, "comment") + 3;
    } else if (d.compare(p, 9, "<![CDATA[") == 0) {
      const size_t q = find("]]>", p + 9, "CDATA section");
      if (open.empty()) w.fail_at(p, "CDATA outside the root element");
      doc.elements[size_t(open.back())].text.push_back(d.substr(p + 9, q - p - 9));
      p = q + 3;
    } else if (d.compare(p, 2, "<?") == 0) {
      p = find("?>", p + 2, "processing instruction") + 2;
    } else if (d.compare(p, 2, "<!") == 0) {
      p = find(">", p + 2, "declaration") + 1;
    } else if (d.compare(p, 2, "</") == 0) {
      size_t q = p + 2;
      while (q < d.size() && is_name_char(d[q])) ++q;
      const std::string_view name = d.substr(p + 2, q - p - 2);
      while (q < d.size() && is_space(d[q])) ++q;
      if (q >= d.size()) w.fail_at(p, "unexpected end of file in </" + std::string(name) + " (truncated file?)");
      if (d[q] != '>') w.fail_at(p, "malformed end tag </" + std::string(name));
      if (open.empty()) w.fail_at(p, "end tag </" + std::string(name) + "> without a start tag");
      const std::string_view top = doc.elements[size_t(open.back())].name;
      if (name != top)
        w.fail_at(p, "end tag </" + std::string(name) + "> does not match <" +
                         std::string(top) + ">");
      open.pop_back();
      p = q + 1;
      if (open.empty()) break; // the root is closed: anything after it is ignored
    } else {
      if (open.empty() && !doc.elements.empty())
        w.fail_at(p, "a second root element (not a VTK XML file?)");
      if (open.size() > 64) w.fail_at(p, "elements nested more than 64 deep");
      XmlElement e;
      e.pos = p;
      size_t q = p + 1;
      while (q < d.size() && is_name_char(d[q])) ++q;
      e.name = d.substr(p + 1, q - p - 1);
      if (e.name.empty()) w.fail_at(p, "malformed tag ('<' not followed by a name)");
      bool self_closing = false;
      for (;;) {
        while (q < d.size() && is_space(d[q])) ++q;
        if (q >= d.size())
          w.fail_at(p, "unexpected end of file in <" + std::string(e.name) + "> (truncated file?)");
        if (d[q] == '>') { ++q; break; }
        if (d[q] == '/' && q + 1 < d.size() && d[q + 1] == '>') { self_closing = true; q += 2; break; }
        const size_t k0 = q;
        while (q < d.size() && is_name_char(d[q])) ++q;
        const std::string_view key = d.substr(k0, q - k0);
        while (q < d.size() && is_space(d[q])) ++q;
        if (key.empty() || q >= d.size() || d[q] != '=')
          w.fail_at(p, "malformed attribute in <" + std::string(e.name) + ">");
        ++q;
        while (q < d.size() && is_space(d[q])) ++q;
        if (q >= d.size() || (d[q] != '"' && d[q] != '\''))
          w.fail_at(p, "attribute " + std::string(key) + " of <" + std::string(e.name) +
                           "> has no quoted value");
        const char quote = d[q];
        const size_t v0 = ++q;
        const size_t v1 = d.find(quote, v0);
        if (v1 == std::string_view::npos)
          w.fail_at(p, "unterminated attribute value in <" + std::string(e.name) + "> (truncated file?)");
        e.attrs.emplace_back(key, decode_entities(w, p, d.substr(v0, v1 - v0)));
        q = v1 + 1;
      }
      const int id = int(doc.elements.size());
      if (!open.empty()) {
        e.parent = open.back();
        doc.elements[size_t(e.parent)].children.push_back(id);
      }
      const bool appended = e.name == "AppendedData" && !self_closing;
      if (appended) {
        const std::string* enc = e.attr("encoding");
        doc.appended_encoding = enc ? *enc : "";
        doc.appended_pos = p;
      }
      doc.elements.push_back(std::move(e));
      p = q;
      if (appended) {
        while (p < d.size() && is_space(d[p])) ++p;
        if (p >= d.size() || d[p] != '_')
          w.fail_at(doc.appended_pos, "AppendedData does not start with '_'");
        doc.appended = p + 1;
        // Raw bytes follow, not parsed as XML; the file must still end with the closing
        // tags, or a file cut short (up to the data) would read as valid.
        size_t end = d.size();
        for (const std::string_view tag : {std::string_view("</VTKFile>"), std::string_view("</AppendedData>")}) {
          while (end > doc.appended && is_space(d[end - 1])) --end;
          if (end < doc.appended + tag.size() || d.substr(end - tag.size(), tag.size()) != tag)
            w.fail_at(d.size(), "file does not end with " + std::string(tag) + " (truncated file?)");
          end -= tag.size();
        }
        return doc;
      }
      if (!self_closing) open.push_back(id);
      else if (open.empty()) break;
    }
  }
  if (doc.elements.empty()) w.fail_at(size_t(0), "no XML element (empty or not a VTK XML file)");
  if (!open.empty())
    w.fail_at(d.size(), "unexpected end of file: <" +
                            std::string(doc.elements[size_t(open.back())].name) +
                            "> is not closed (truncated file?)");
  return doc;
}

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
