#pragma once
/// @file
/// The one page renderer of the self-contained HTML reports (certify's and
/// tune's report.html): the head with its inline CSS, the verdict box, the
/// navigation, sections, tables (each in a wrapper, with headers and cells
/// that wrap, so that a wide table fits the page and at worst scrolls
/// within its own box), figures embedded as data: URIs, the provenance table
/// and the script with which a headless browser confirms that every figure
/// decoded (body attribute data-images-loaded="ok/all") and that every table
/// fits the window (data-wide-tables="wide/all").

#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace apverify::reports {

/// One table cell.
struct HtmlCell {
  std::string html;   ///< its content, already HTML (see TextCell)
  std::string cls;    ///< class: "pass", "fail", "na", "num" or ""
  std::string title;  ///< tooltip, plain text ("" none)
};
/// A cell of plain text (escaped here).
HtmlCell TextCell(const std::string& text, const std::string& cls = "",
                  const std::string& title = "");

/// A cell of a file path (escaped, with line breaks allowed after each '/').
HtmlCell PathCell(const std::string& path, const std::string& cls = "");
/// Plain text escaped, with line breaks allowed after each '/'.
std::string BreakablePath(const std::string& text);

/// A table: a header row of plain text and rows of cells.
struct HtmlTable {
  std::string id;                           ///< "" for none
  std::vector<std::string> header;          ///< plain text
  std::vector<std::vector<HtmlCell>> rows;
  bool compact{false};                      ///< a smaller font, for many columns
};

/// Label and plain-text value of a provenance row.
using HtmlRows = std::vector<std::pair<std::string, std::string>>;

/// A report page, written top to bottom; Finish() closes it.
class HtmlPage {
 public:
  /// `title` (plain text) is the document's <title>; `heading` its <h1>.
  HtmlPage(const std::string& title, const std::string& heading);
  /// The verdict box (id "verdict", attribute data-verdict "pass" or
  /// "fail"): "`lead` <strong>`word`</strong> — `text_html`".
  void Verdict(bool pass, const std::string& lead, const std::string& word,
               const std::string& text_html);
  /// "Contents:" links to the sections (id, label).
  void Nav(const HtmlRows& links);
  void Section(const std::string& id, const std::string& title);
  void Subsection(const std::string& title);
  /// A bulleted list of plain-text items.
  void List(const std::vector<std::string>& items, const std::string& id = "");
  void Paragraph(const std::string& html, const std::string& id = "",
                 const std::string& cls = "");
  void Table(const HtmlTable& table);
  /// A Markdown table (reports/html.h's MarkdownTableToHtml) in the wrapper.
  void MarkdownTable(const std::string& markdown);
  /// The PNG `dir`/`file` embedded (or a note that it is missing).
  void Figure(const std::string& dir, const std::string& file, const std::string& caption);
  /// Figures side by side (two columns; one below the other on a narrow window).
  void FigureRow(const std::string& dir,
                 const std::vector<std::pair<std::string, std::string>>& files);
  /// Preformatted plain text.
  void Pre(const std::string& text);
  /// Raw HTML.
  void Html(const std::string& html);
  /// A two-column table of plain-text rows (provenance; paths may break
  /// after a '/').
  void KeyValueTable(const HtmlRows& rows, const std::string& id = "");
  /// The page with the closing script.
  std::string Finish();

 private:
  std::ostringstream h_;
};

}  // namespace apverify::reports
