#include "reports/html_page.h"

#include "reports/html.h"

namespace apverify::reports {
namespace {

// Tables: the wrapper scrolls what cannot shrink, headers and text cells
// wrap (a word longer than its column breaks), numbers stay on one line, and
// tables of many columns (class compact) take a smaller font.
const char* const kCss =
    "body{font-family:sans-serif;max-width:1300px;margin:1.5em auto;padding:0 1em;color:#111}\n"
    "h1{font-size:1.6em}h2{border-bottom:1px solid #bbb;margin-top:1.6em}\n"
    ".table-wrap{max-width:100%;overflow-x:auto}\n"
    "table{border-collapse:collapse;margin:.6em 0;font-size:.92em;max-width:100%}\n"
    "td,th{border:1px solid #ccc;padding:.25em .4em;text-align:left;vertical-align:top;"
    "overflow-wrap:break-word}\n"
    "table.compact{font-size:.84em}\n"
    "th{background:#f2f2f2;white-space:normal}td.num{white-space:nowrap;text-align:right}\n"
    ".pass{background:#d8f3d8}.fail{background:#f7c8c8;font-weight:bold}.na{color:#777}\n"
    "#verdict{font-size:1.5em;padding:.6em 1em;border-radius:6px;margin:1em 0}\n"
    "#verdict.pass{border:2px solid #2a7a2a}#verdict.fail{border:2px solid #a00}\n"
    "figure{margin:1em 0}figure img{max-width:100%;border:1px solid #ddd}\n"
    ".figrow{display:flex;flex-wrap:wrap;gap:1em}.figrow figure{flex:1 1 560px;min-width:0}\n"
    "code{background:#f4f4f4;padding:0 .2em;overflow-wrap:anywhere}"
    "pre{background:#f4f4f4;padding:.5em;overflow-x:auto}\n";

// Lets a headless browser confirm that every embedded figure decoded and
// that no table runs past the window or its wrapper.
const char* const kScript =
    "<script>\nwindow.addEventListener('load', function () {\n"
    "  var imgs = document.images, ok = 0;\n"
    "  for (var i = 0; i < imgs.length; ++i) if (imgs[i].complete && imgs[i].naturalWidth > 0) ++ok;\n"
    "  document.body.setAttribute('data-images-loaded', ok + '/' + imgs.length);\n"
    "  var tables = document.getElementsByTagName('table'), wide = 0;\n"
    "  var right = document.documentElement.clientWidth;\n"
    "  for (var j = 0; j < tables.length; ++j) {\n"
    "    var w = tables[j].parentElement;\n"
    "    if (tables[j].getBoundingClientRect().right > right + 0.5 ||\n"
    "        w.scrollWidth > w.clientWidth + 1) ++wide;\n"
    "  }\n"
    "  document.body.setAttribute('data-wide-tables', wide + '/' + tables.length);\n"
    "});\n</script>\n";

std::string Attr(const char* name, const std::string& value) {
  return value.empty() ? "" : std::string(" ") + name + "=\"" + EscapeXml(value) + "\"";
}

}  // namespace

HtmlCell TextCell(const std::string& text, const std::string& cls, const std::string& title) {
  return {EscapeXml(text), cls, title};
}

std::string BreakablePath(const std::string& text) {
  std::string out;
  for (char c : EscapeXml(text)) {
    out += c;
    if (c == '/') out += "<wbr>";
  }
  return out;
}

HtmlCell PathCell(const std::string& path, const std::string& cls) {
  return {BreakablePath(path), cls, ""};
}

HtmlPage::HtmlPage(const std::string& title, const std::string& heading) {
  h_ << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n"
     << "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n"
     << "<title>" << EscapeXml(title) << "</title>\n<style>\n"
     << kCss << "</style></head><body>\n";
  h_ << "<h1>" << EscapeXml(heading) << "</h1>\n";
}

void HtmlPage::Verdict(bool pass, const std::string& lead, const std::string& word,
                       const std::string& text_html) {
  const char* v = pass ? "pass" : "fail";
  h_ << "<div id=\"verdict\" class=\"" << v << "\" data-verdict=\"" << v << "\">"
     << EscapeXml(lead) << " <strong>" << EscapeXml(word) << "</strong> — " << text_html
     << "</div>\n";
}

void HtmlPage::Nav(const HtmlRows& links) {
  h_ << "<nav>Contents: ";
  for (size_t i = 0; i < links.size(); ++i)
    h_ << (i ? " · " : "") << "<a href=\"#" << EscapeXml(links[i].first) << "\">"
       << EscapeXml(links[i].second) << "</a>";
  h_ << "</nav>\n";
}

void HtmlPage::Section(const std::string& id, const std::string& title) {
  h_ << "<h2" << Attr("id", id) << ">" << EscapeXml(title) << "</h2>\n";
}

void HtmlPage::Subsection(const std::string& title) {
  h_ << "<h3>" << EscapeXml(title) << "</h3>\n";
}

void HtmlPage::List(const std::vector<std::string>& items, const std::string& id) {
  h_ << "<ul" << Attr("id", id) << ">\n";
  for (const std::string& i : items) h_ << "<li>" << EscapeXml(i) << "</li>\n";
  h_ << "</ul>\n";
}

void HtmlPage::Paragraph(const std::string& html, const std::string& id, const std::string& cls) {
  h_ << "<p" << Attr("id", id) << Attr("class", cls) << ">" << html << "</p>\n";
}

void HtmlPage::Table(const HtmlTable& t) {
  h_ << "<div class=\"table-wrap\"><table" << Attr("id", t.id)
     << Attr("class", t.compact ? "compact" : "") << ">";
  if (!t.header.empty()) {
    h_ << "<tr>";
    for (const std::string& c : t.header) h_ << "<th>" << EscapeXml(c) << "</th>";
    h_ << "</tr>";
  }
  h_ << "\n";
  for (const auto& row : t.rows) {
    h_ << "<tr>";
    for (const HtmlCell& c : row)
      h_ << "<td" << Attr("class", c.cls) << Attr("title", c.title) << ">" << c.html << "</td>";
    h_ << "</tr>\n";
  }
  h_ << "</table></div>\n";
}

void HtmlPage::MarkdownTable(const std::string& markdown) {
  h_ << "<div class=\"table-wrap\">" << MarkdownTableToHtml(markdown) << "</div>\n";
}

void HtmlPage::Figure(const std::string& dir, const std::string& file,
                      const std::string& caption) {
  h_ << FigureHtml(dir, file, caption);
}

void HtmlPage::FigureRow(const std::string& dir,
                         const std::vector<std::pair<std::string, std::string>>& files) {
  h_ << "<div class=\"figrow\">\n";
  for (const auto& [file, caption] : files) h_ << FigureHtml(dir, file, caption);
  h_ << "</div>\n";
}

void HtmlPage::Pre(const std::string& text) { h_ << "<pre>" << EscapeXml(text) << "</pre>\n"; }

void HtmlPage::Html(const std::string& html) { h_ << html; }

void HtmlPage::KeyValueTable(const HtmlRows& rows, const std::string& id) {
  HtmlTable t;
  t.id = id;
  for (const auto& [k, v] : rows) t.rows.push_back({PathCell(k), PathCell(v)});
  Table(t);
}

std::string HtmlPage::Finish() {
  h_ << kScript << "</body></html>\n";
  return h_.str();
}

}  // namespace apverify::reports
