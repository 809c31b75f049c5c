#include "reports/html.h"

#include <cstdint>
#include <fstream>
#include <sstream>
#include <vector>

namespace apverify::reports {

std::string EscapeXml(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&#39;"; break;
      default:
        // XML 1.0 allows no control characters but tab, LF and CR.
        if (static_cast<unsigned char>(c) < 0x20 && c != '\t' && c != '\n' && c != '\r')
          out += '?';
        else
          out += c;
    }
  }
  return out;
}

std::string Base64(const std::string& bytes) {
  static const char* k = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const uint32_t v = (uint8_t(bytes[i]) << 16) | (uint8_t(bytes[i + 1]) << 8) | uint8_t(bytes[i + 2]);
    out += k[v >> 18];
    out += k[(v >> 12) & 63];
    out += k[(v >> 6) & 63];
    out += k[v & 63];
  }
  if (i + 1 == bytes.size()) {
    const uint32_t v = uint8_t(bytes[i]) << 16;
    out += k[v >> 18];
    out += k[(v >> 12) & 63];
    out += "==";
  } else if (i + 2 == bytes.size()) {
    const uint32_t v = (uint8_t(bytes[i]) << 16) | (uint8_t(bytes[i + 1]) << 8);
    out += k[v >> 18];
    out += k[(v >> 12) & 63];
    out += k[(v >> 6) & 63];
    out += '=';
  }
  return out;
}

// A Markdown table ("| a | b |" rows, the second the alignment row) as HTML.
std::string MarkdownTableToHtml(const std::string& md) {
  std::istringstream in(md);
  std::ostringstream h;
  h << "<table>\n";
  std::string line;
  int row = 0;
  while (std::getline(in, line)) {
    if (line.size() < 2 || line[0] != '|') continue;
    if (row++ == 1) continue;  // |---|---|
    std::vector<std::string> cells;
    size_t pos = 1;
    for (size_t bar; (bar = line.find('|', pos)) != std::string::npos; pos = bar + 1) {
      std::string cell = line.substr(pos, bar - pos);
      cell.erase(0, cell.find_first_not_of(' '));
      cell.erase(cell.find_last_not_of(' ') + 1);
      cells.push_back(cell);
    }
    h << "<tr>";
    for (const auto& c : cells) {
      std::string text = c;
      bool bold = text.size() > 4 && text.rfind("**", 0) == 0;
      if (bold) text = text.substr(2, text.size() - 4);
      h << (row == 1 ? "<th>" : "<td>") << (bold ? "<strong>" : "") << EscapeXml(text)
        << (bold ? "</strong>" : "") << (row == 1 ? "</th>" : "</td>");
    }
    h << "</tr>\n";
  }
  h << "</table>\n";
  return h.str();
}

std::string FigureHtml(const std::string& dir, const std::string& file,
                       const std::string& caption) {
  std::ifstream in(dir + "/" + file, std::ios::binary);
  std::ostringstream bytes;
  bytes << in.rdbuf();
  std::ostringstream h;
  h << "<figure>";
  if (in && !bytes.str().empty())
    h << "<img alt=\"" << EscapeXml(caption) << "\" src=\"data:image/png;base64,"
      << Base64(bytes.str()) << "\">";
  else
    h << "<p class=\"fail\">figure " << EscapeXml(file) << " is missing</p>";
  h << "<figcaption>" << EscapeXml(caption) << " (" << EscapeXml(file) << ")</figcaption></figure>\n";
  return h.str();
}

}  // namespace apverify::reports
