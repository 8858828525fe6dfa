#include "sabci/lsl/stream_info.hpp"

#include <cstdio>
#include <optional>
#include <sstream>

#include "common/parse_number.hpp"
#include "sabci/lsl/limits.hpp"
#include "text.hpp"

namespace sabci::lsl {

namespace {

// query terms may sit in brackets: "session_id='x' and (name='y')"
constexpr const char* kSpaceAndBrackets = " \t\r\n()";

std::string escape(const std::string& s) {
  std::string o;
  for (char c : s) {
    switch (c) {
      case '&':
        o += "&amp;";
        break;
      case '<':
        o += "&lt;";
        break;
      case '>':
        o += "&gt;";
        break;
      case '"':
        o += "&quot;";
        break;
      case '\'':
        o += "&apos;";
        break;
      default:
        o += c;
    }
  }
  return o;
}

// UTF-8 of a code point (XML character references may name any of them).
void appendUtf8(std::string& o, unsigned long cp) {
  if (cp < 0x80) {
    o += static_cast<char>(cp);
  } else if (cp < 0x800) {
    o += static_cast<char>(0xC0 | (cp >> 6));
    o += static_cast<char>(0x80 | (cp & 0x3F));
  } else if (cp < 0x10000) {
    o += static_cast<char>(0xE0 | (cp >> 12));
    o += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
    o += static_cast<char>(0x80 | (cp & 0x3F));
  } else {
    o += static_cast<char>(0xF0 | (cp >> 18));
    o += static_cast<char>(0x80 | ((cp >> 12) & 0x3F));
    o += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
    o += static_cast<char>(0x80 | (cp & 0x3F));
  }
}

// The five predefined entities and character references (&#65; &#x41;). Anything else, or a
// reference that is not a valid code point (&#; &#99999999999; &#xD800;), stays as written.
std::string unescape(const std::string& s) {
  std::string o;
  o.reserve(s.size());
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s[i] != '&') {
      o += s[i];
      continue;
    }
    const auto semi = s.find(';', i);
    if (semi == std::string::npos || semi - i > 12) {
      o += s[i];
      continue;
    }
    const std::string ent = s.substr(i + 1, semi - i - 1);
    std::optional<long long> cp;
    if (ent.size() > 1 && ent[0] == '#')
      cp = ent[1] == 'x' ? parse::integer(std::string_view(ent).substr(2), 1, 0x10FFFF, 16)
                         : parse::integer(std::string_view(ent).substr(1), 1, 0x10FFFF, 10);
    if (ent == "amp")
      o += '&';
    else if (ent == "lt")
      o += '<';
    else if (ent == "gt")
      o += '>';
    else if (ent == "quot")
      o += '"';
    else if (ent == "apos")
      o += '\'';
    else if (cp && (*cp < 0xD800 || *cp > 0xDFFF) && ent.find_first_of(" +-", 1) == std::string::npos)
      appendUtf8(o, static_cast<unsigned long>(*cp));
    else {
      o += s[i];
      continue;
    }
    i = semi;
  }
  return o;
}

// liblsl writes doubles with its locale-independent to_string (precision 17 shortest form).
std::string number(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

void element(std::ostringstream& o, const char* name, const std::string& value) {
  o << "\t<" << name;
  if (value.empty())
    o << " />\n";
  else
    o << ">" << escape(value) << "</" << name << ">\n";
}

// The text of the first <name>...</name> (or <name /> = "") inside `xml` from `from`.
bool child(const std::string& xml, const std::string& name, std::string& out, std::size_t from = 0) {
  const std::string open = "<" + name;
  std::size_t at = from;
  for (;;) {
    at = xml.find(open, at);
    if (at == std::string::npos) return false;
    const char next = at + open.size() < xml.size() ? xml[at + open.size()] : '\0';
    if (next == '>' || next == ' ' || next == '/' || next == '\t' || next == '\n') break;
    at += open.size();
  }
  const auto close_tag = xml.find('>', at);
  if (close_tag == std::string::npos) return false;
  if (xml[close_tag - 1] == '/') {
    out.clear();
    return true;
  }
  const auto end = xml.find("</" + name + ">", close_tag);
  if (end == std::string::npos) return false;
  out = unescape(xml.substr(close_tag + 1, end - close_tag - 1));
  return true;
}

std::string fieldValue(const StreamInfo& i, const std::string& field, bool& known) {
  known = true;
  if (field == "name") return i.name;
  if (field == "type") return i.type;
  if (field == "source_id") return i.source_id;
  if (field == "session_id") return i.session_id;
  if (field == "hostname") return i.hostname;
  if (field == "uid") return i.uid;
  if (field == "channel_format") return formatName(i.format);
  if (field == "channel_count") return std::to_string(i.channel_count);
  known = false;
  return "";
}

}  // namespace

std::string toXml(const StreamInfo& i, bool with_desc) {
  std::ostringstream o;
  o << "<?xml version=\"1.0\"?>\n<info>\n";
  element(o, "name", i.name);
  element(o, "type", i.type);
  element(o, "channel_count", std::to_string(i.channel_count));
  element(o, "channel_format", formatName(i.format));
  element(o, "source_id", i.source_id);
  element(o, "nominal_srate", number(i.nominal_srate));
  element(o, "version", number(i.version / 100.0));
  element(o, "created_at", number(i.created_at));
  element(o, "uid", i.uid);
  element(o, "session_id", i.session_id);
  element(o, "hostname", i.hostname);
  element(o, "v4address", i.v4address);
  element(o, "v4data_port", std::to_string(i.v4data_port));
  element(o, "v4service_port", std::to_string(i.v4service_port));
  element(o, "v6address", i.v6address);
  element(o, "v6data_port", std::to_string(i.v6data_port));
  element(o, "v6service_port", std::to_string(i.v6service_port));
  if (with_desc && !i.channel_labels.empty()) {
    o << "\t<desc>\n\t\t<channels>\n";
    for (const auto& l : i.channel_labels)
      o << "\t\t\t<channel>\n\t\t\t\t<label>" << escape(l) << "</label>\n\t\t\t\t<unit>microvolts</unit>\n"
        << "\t\t\t\t<type>EEG</type>\n\t\t\t</channel>\n";
    o << "\t\t</channels>\n\t</desc>\n";
  } else {
    o << "\t<desc />\n";
  }
  o << "</info>\n";
  return o.str();
}

bool xmlChild(const std::string& xml, const std::string& name, std::string& out, std::size_t from) {
  return child(xml, name, out, from);
}

Result<StreamInfo> parseXml(const std::string& xml, HeaderSource from) {
  auto bad = [](const std::string& what) -> Error { return {ErrorCode::kProtocol, "LSL header: " + what}; };
  if (xml.size() > limits::kMaxHeaderBytes) return bad("longer than " + std::to_string(limits::kMaxHeaderBytes) + " bytes");
  StreamInfo i;
  std::string body;
  if (!child(xml, "info", body)) return bad("no <info> element");
  auto text = [&](const char* name, std::string& out) { return child(body, name, out); };
  // a field that is present must be a number in range; an absent or empty one keeps its default
  auto integer = [&](const char* name, int& out, long long lo, long long hi) -> bool {
    std::string v;
    if (!text(name, v) || parse::trimmed(v).empty()) return true;
    const auto n = parse::integer(v, lo, hi);
    if (n) out = static_cast<int>(*n);
    return n.has_value();
  };
  auto real = [&](const char* name, double& out, double lo, double hi) -> bool {
    std::string v;
    if (!text(name, v) || parse::trimmed(v).empty()) return true;
    const auto x = parse::real(v, lo, hi);
    if (x) out = *x;
    return x.has_value();
  };
  if (!text("name", i.name) || i.name.empty()) return bad("empty <name>");
  text("type", i.type);
  std::string v;
  if (!text("channel_count", v)) return bad("no <channel_count>");
  const auto count = parse::integer(v, 0, limits::kMaxChannels);
  if (!count) return bad("<channel_count> '" + v.substr(0, 32) + "' is not a count in 0.." + std::to_string(limits::kMaxChannels));
  i.channel_count = static_cast<int>(*count);
  if (!text("channel_format", v)) return bad("no <channel_format>");
  auto f = parseFormat(v);
  if (!f) return f.error();
  i.format = *f;
  text("source_id", i.source_id);
  if (!real("nominal_srate", i.nominal_srate, 0, limits::kMaxRateHz))
    return bad("<nominal_srate> is not a rate in 0.." + std::to_string(static_cast<int>(limits::kMaxRateHz)) + " Hz");
  double version = 1.10;
  if (!real("version", version, 0, 100)) return bad("<version> is not a version number");
  i.version = static_cast<int>(version * 100 + 0.5);
  if (!real("created_at", i.created_at, -1e12, 1e12)) return bad("<created_at> is not a time");
  if ((!text("uid", i.uid) || i.uid.empty()) && from == HeaderSource::kPeer) return bad("empty <uid>");
  text("session_id", i.session_id);
  text("hostname", i.hostname);
  text("v4address", i.v4address);
  text("v6address", i.v6address);
  if (!integer("v4data_port", i.v4data_port, 0, 65535) || !integer("v4service_port", i.v4service_port, 0, 65535) ||
      !integer("v6data_port", i.v6data_port, 0, 65535) || !integer("v6service_port", i.v6service_port, 0, 65535))
    return bad("port out of range");
  for (const std::string* field : {&i.name, &i.type, &i.source_id, &i.uid, &i.session_id, &i.hostname, &i.v4address,
                                   &i.v6address})
    if (field->size() > limits::kMaxFieldBytes) return bad("a field longer than " + std::to_string(limits::kMaxFieldBytes) + " bytes");
  std::string desc;
  if (child(body, "desc", desc)) {
    std::size_t at = 0;
    while ((at = desc.find("<channel>", at)) != std::string::npos &&
           i.channel_labels.size() < static_cast<std::size_t>(i.channel_count)) {
      const auto end = desc.find("</channel>", at);
      if (end == std::string::npos) break;
      std::string label, unit;
      const std::string channel = desc.substr(at, end - at);
      child(channel, "label", label);
      child(channel, "unit", unit);
      if (label.size() > limits::kMaxFieldBytes) label.resize(limits::kMaxFieldBytes);
      if (unit.size() > limits::kMaxFieldBytes) unit.resize(limits::kMaxFieldBytes);
      i.channel_labels.push_back(label);
      i.channel_units.push_back(unit);
      at = end;
    }
  }
  return i;
}

bool matchesQuery(const StreamInfo& info, const std::string& query) {
  const std::string q = text::trim(query, kSpaceAndBrackets);
  if (q.empty()) return true;
  std::size_t at = 0;
  while (at <= q.size()) {
    auto next = q.find(" and ", at);
    const std::string term =
        text::trim(q.substr(at, next == std::string::npos ? std::string::npos : next - at), kSpaceAndBrackets);
    const auto eq = term.find('=');
    if (eq == std::string::npos || term.size() < eq + 3) return false;
    const std::string field = text::trim(term.substr(0, eq), kSpaceAndBrackets);
    std::string value = text::trim(term.substr(eq + 1), kSpaceAndBrackets);
    if (value.size() < 2 || (value.front() != '\'' && value.front() != '"') || value.back() != value.front())
      return false;
    value = value.substr(1, value.size() - 2);
    bool known = false;
    if (fieldValue(info, field, known) != value || !known) return false;
    if (next == std::string::npos) break;
    at = next + 5;
  }
  return true;
}

}  // namespace sabci::lsl
