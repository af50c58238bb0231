#pragma once
// A self-contained HTML report: inline CSS (screen and print), headings, paragraphs, figures
// holding inline SVG, and tables. No script, no external resource: it opens offline and
// prints as it looks.
#include <string>
#include <vector>

namespace prefpush::report {

class HtmlPage {
 public:
  explicit HtmlPage(std::string title);
  void heading(const std::string& text, int level = 2);
  void paragraph(const std::string& text);  // escaped
  void raw(const std::string& html);        // already HTML
  void figure(const std::string& svg, const std::string& caption);
  // A table; cells are escaped. `numeric` columns are right-aligned.
  void table(const std::vector<std::string>& header,
             const std::vector<std::vector<std::string>>& rows, const std::string& caption = "",
             const std::vector<bool>& numeric = {});
  std::string str() const;

 private:
  std::string title_;
  std::string body_;
};

}  // namespace prefpush::report
