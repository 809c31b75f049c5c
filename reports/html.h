#pragma once
/// @file
/// Small pieces of the self-contained HTML reports.

#include <string>

namespace apverify::reports {

/// Text made safe for XML/HTML.
std::string EscapeXml(const std::string& text);
/// Standard base64 (RFC 4648) of bytes.
std::string Base64(const std::string& bytes);
/// A Markdown table ("| a | b |" rows, the second the alignment row) as an
/// HTML table (cells escaped, **bold** kept).
std::string MarkdownTableToHtml(const std::string& markdown);
/// A <figure> with the PNG `dir`/`file` embedded as a data: URI, or a note
/// that it is missing.
std::string FigureHtml(const std::string& dir, const std::string& file,
                       const std::string& caption);

}  // namespace apverify::reports
