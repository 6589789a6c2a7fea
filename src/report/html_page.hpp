#pragma once
// The report's HTML page (private to the report library): the template, its style and its
// script. Everything passed in is already HTML (text through io::htmlText()), a data: URI, or
// JSON through io::scriptJson().

#include <string>
#include <vector>

namespace jumpopt::report {

struct PageFigure {
  std::string name, title, caption, data_uri;
  int width = 0, height = 0;
  bool png = true;
};

struct PageContent {
  std::string title, subtitle, summary;
  std::vector<PageFigure> figures;
  std::vector<std::string> notes;
  std::string animation_json = "null";
};

std::string renderPage(const PageContent& page);

}  // namespace jumpopt::report
