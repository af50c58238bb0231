#include "report/html_page.hpp"

#include "report/text.hpp"

namespace prefpush::report {
namespace {

const char* kStyle = R"css(
  :root { color-scheme: light; }
  body { font-family: system-ui, -apple-system, "Segoe UI", Roboto, sans-serif; margin: 0 auto;
         max-width: 980px; padding: 16px; color: #1a1a1a; line-height: 1.45; }
  h1 { font-size: 1.5rem; margin: 0.2rem 0 0.6rem; }
  h2 { font-size: 1.15rem; margin: 1.6rem 0 0.4rem; border-bottom: 1px solid #ddd; }
  figure { margin: 0.8rem 0 1.2rem; break-inside: avoid; page-break-inside: avoid; }
  figure svg { max-width: 100%; height: auto; display: block; }
  figcaption { font-size: 0.85rem; color: #444; margin-top: 0.2rem; }
  table { border-collapse: collapse; margin: 0.5rem 0 1rem; font-size: 0.9rem;
          break-inside: avoid; page-break-inside: avoid; }
  .table-caption { font-size: 0.85rem; color: #444; margin: 0.5rem 0 0.3rem; }
  th, td { border-bottom: 1px solid #ddd; padding: 3px 10px; text-align: left; }
  td.num, th.num { text-align: right; font-variant-numeric: tabular-nums; }
  td.num { white-space: nowrap; }
  /* A wide table scrolls on a narrow screen instead of widening the page. */
  .table-wrap { overflow-x: auto; }
  .meta { color: #555; font-size: 0.9rem; }
  .cols { display: flex; flex-wrap: wrap; gap: 0 24px; }
  @media print {
    body { max-width: none; padding: 0; }
    h2 { break-after: avoid; page-break-after: avoid; }
    .table-wrap { overflow: visible; }
  }
)css";

}  // namespace

HtmlPage::HtmlPage(std::string title) : title_(std::move(title)) {
  body_ += "<h1>" + escape(title_) + "</h1>\n";
}

void HtmlPage::heading(const std::string& text, int level) {
  const std::string h = "h" + std::to_string(level);
  body_ += "<" + h + ">" + escape(text) + "</" + h + ">\n";
}

void HtmlPage::paragraph(const std::string& text) {
  body_ += "<p>" + escape(text) + "</p>\n";
}

void HtmlPage::raw(const std::string& html) {
  body_ += html;
}

void HtmlPage::figure(const std::string& svg, const std::string& caption) {
  body_ += "<figure>\n" + svg;
  if (!caption.empty()) body_ += "<figcaption>" + escape(caption) + "</figcaption>\n";
  body_ += "</figure>\n";
}

void HtmlPage::table(const std::vector<std::string>& header,
                     const std::vector<std::vector<std::string>>& rows, const std::string& caption,
                     const std::vector<bool>& numeric) {
  auto cls = [&](std::size_t i) {
    return i < numeric.size() && numeric[i] ? std::string(" class=\"num\"") : std::string();
  };
  // The caption sits above the scrolling wrapper so that it wraps to the page, not to the table.
  if (!caption.empty()) body_ += "<p class=\"table-caption\">" + escape(caption) + "</p>\n";
  body_ += "<div class=\"table-wrap\"><table>\n";
  body_ += "<thead><tr>";
  for (std::size_t i = 0; i < header.size(); ++i)
    body_ += "<th" + cls(i) + ">" + escape(header[i]) + "</th>";
  body_ += "</tr></thead>\n<tbody>\n";
  for (const auto& row : rows) {
    body_ += "<tr>";
    for (std::size_t i = 0; i < row.size(); ++i)
      body_ += "<td" + cls(i) + ">" + escape(row[i]) + "</td>";
    body_ += "</tr>\n";
  }
  body_ += "</tbody>\n</table></div>\n";
}

std::string HtmlPage::str() const {
  return "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
         "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n<title>" +
         escape(title_) + "</title>\n<style>" + kStyle + "</style>\n</head>\n<body>\n" + body_ +
         "</body>\n</html>\n";
}

}  // namespace prefpush::report
