#include "report/report_table.h"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cstdlib>

#include "dataset/csv.h"

namespace depth_hints {
namespace {

// "12", "0.8731", "-3", "61.2%", "1.5e-05": right-aligned in text tables.
bool LooksNumeric(const std::string& cell) {
  if (cell.empty()) return false;
  std::string number = cell.back() == '%' ? cell.substr(0, cell.size() - 1) : cell;
  char* end = nullptr;
  std::strtod(number.c_str(), &end);
  return end != number.c_str() && *end == '\0';
}

std::string CsvLine(const std::vector<std::string>& cells) {
  std::string line;
  for (size_t i = 0; i < cells.size(); ++i) {
    if (i > 0) line += ',';
    line += CsvField(cells[i]);
  }
  return line + "\r\n";
}

}  // namespace

std::string FormatTableText(const ReportTable& table) {
  // A column is right-aligned, header included, when its cells are numbers (or "-").
  std::vector<size_t> widths(table.columns.size(), 0);
  std::vector<bool> numeric(table.columns.size(), !table.rows.empty());
  for (size_t c = 0; c < table.columns.size(); ++c) widths[c] = table.columns[c].size();
  for (const auto& row : table.rows) {
    for (size_t c = 0; c < row.size() && c < widths.size(); ++c) {
      widths[c] = std::max(widths[c], row[c].size());
      if (row[c] != "-" && !LooksNumeric(row[c])) numeric[c] = false;
    }
  }
  const auto line = [&](const std::vector<std::string>& cells) {
    std::string text = " ";
    for (size_t c = 0; c < widths.size(); ++c) {
      const std::string& cell = c < cells.size() ? cells[c] : std::string();
      text += ' ';
      text += numeric[c] ? fmt::format("{:>{}}", cell, widths[c])
                         : fmt::format("{:<{}}", cell, widths[c]);
    }
    while (!text.empty() && text.back() == ' ') text.pop_back();
    return text + '\n';
  };
  std::string text = table.title + '\n';
  if (!table.note.empty()) text += "  " + table.note + '\n';
  text += line(table.columns);
  for (const auto& row : table.rows) text += line(row);
  return text;
}

std::string FormatTableCsv(const ReportTable& table) {
  std::string text = CsvLine(table.columns);
  for (const auto& row : table.rows) text += CsvLine(row);
  return text;
}

std::string HtmlAnchor(const std::string& title) {
  std::string anchor;
  for (const char c : title) {
    if (std::isalnum(static_cast<unsigned char>(c))) {
      anchor += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    } else if (!anchor.empty() && anchor.back() != '-') {
      anchor += '-';
    }
  }
  while (!anchor.empty() && anchor.back() == '-') anchor.pop_back();
  return anchor;
}

std::string FormatTableHtml(const ReportTable& table) {
  std::string html =
      fmt::format("<h2 id=\"{}\">{}</h2>\n", HtmlAnchor(table.title), EscapeHtml(table.title));
  if (!table.note.empty())
    html += fmt::format("<p class=\"note\">{}</p>\n", EscapeHtml(table.note));
  html += "<table>\n<thead><tr>";
  for (const std::string& column : table.columns) {
    html += fmt::format("<th>{}</th>", EscapeHtml(column));
  }
  html += "</tr></thead>\n<tbody>\n";
  for (const auto& row : table.rows) {
    html += "<tr>";
    for (const std::string& cell : row) {
      html += fmt::format(LooksNumeric(cell) ? "<td class=\"n\">{}</td>" : "<td>{}</td>",
                          EscapeHtml(cell));
    }
    html += "</tr>\n";
  }
  return html + "</tbody>\n</table>\n";
}

std::string EscapeHtml(const std::string& text) {
  std::string escaped;
  escaped.reserve(text.size());
  for (const char c : text) {
    switch (c) {
      case '&':
        escaped += "&amp;";
        break;
      case '<':
        escaped += "&lt;";
        break;
      case '>':
        escaped += "&gt;";
        break;
      case '"':
        escaped += "&quot;";
        break;
      case '\'':
        escaped += "&#39;";
        break;
      default:
        escaped += c;
    }
  }
  return escaped;
}

}  // namespace depth_hints
