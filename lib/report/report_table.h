// A table of a report, rendered as aligned terminal text, CSV or an HTML <table>.
#pragma once

#include <string>
#include <vector>

namespace depth_hints {

struct ReportTable {
  std::string title;
  std::string note;  // one sentence under the title; may be empty
  std::vector<std::string> columns;
  std::vector<std::vector<std::string>> rows;  // each as many cells as columns
};

// Title, note, then the columns padded to their widest cell; columns of numbers are
// right-aligned, the others left-aligned.
std::string FormatTableText(const ReportTable& table);
// RFC 4180: a header line of the columns, then one line per row; cells quoted when needed.
std::string FormatTableCsv(const ReportTable& table);
// <h2 id="ANCHOR"> title, <p> note, <table> with <thead> and <tbody>; all text HTML-escaped.
// ANCHOR is HtmlAnchor(title).
std::string FormatTableHtml(const ReportTable& table);
// A fragment name for `title`: its letters and digits lower-cased, other runs as one '-'.
std::string HtmlAnchor(const std::string& title);

// Text with &, <, >, " and ' escaped for HTML.
std::string EscapeHtml(const std::string& text);

}  // namespace depth_hints
