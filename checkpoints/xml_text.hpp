#pragma once
// Text for the XML sidecars (XDMF, VTK .vtu and .pvd): one escaping and one number format.
#include <charconv>
#include <string>

namespace gs::ckpt {

// s with the five XML special characters as entities, for attribute values and text.
inline std::string escape_xml(const std::string& s) {
  std::string out;
  for (char ch : s) {
    switch (ch) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&apos;"; break;
      default: out += ch;
    }
  }
  return out;
}

// The shortest text that reads back as the same double (times, box sizes).
inline std::string shortest(double v) {
  char text[32];
  const auto r = std::to_chars(text, text + sizeof text, v);
  return std::string(text, r.ptr);
}

}  // namespace gs::ckpt
