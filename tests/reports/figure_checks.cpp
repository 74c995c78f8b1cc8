#include "figure_checks.h"

#include <cctype>
#include <cmath>
#include <map>
#include <optional>
#include <sstream>

namespace abcirl::report::figure_checks {
namespace {

// The name of the element starting at text[k] (just after '<').
std::string name_at(const std::string& text, std::size_t k) {
  std::size_t end = k;
  while (end < text.size() && !std::isspace(static_cast<unsigned char>(text[end])) &&
         text[end] != '>' && text[end] != '/') {
    ++end;
  }
  return text.substr(k, end - k);
}

// The script's lines with gnuplot's "\" continuations joined.
std::vector<std::string> script_lines(const std::string& script) {
  std::vector<std::string> lines;
  std::string current;
  std::istringstream in(script);
  for (std::string line; std::getline(in, line);) {
    if (!line.empty() && line.back() == '\\') {
      current += line.substr(0, line.size() - 1);
      continue;
    }
    lines.push_back(current + line);
    current.clear();
  }
  return lines;
}

// The elements of a plot command, split at top-level commas (outside quotes and brackets).
std::vector<std::string> plot_elements(const std::string& command) {
  std::vector<std::string> elements;
  std::string current;
  bool quoted = false;
  int depth = 0;
  for (const char c : command) {
    if (c == '\'') quoted = !quoted;  // '' inside a quote toggles twice: still quoted
    if (!quoted && (c == '(' || c == '[')) ++depth;
    if (!quoted && (c == ')' || c == ']')) --depth;
    if (!quoted && depth == 0 && c == ',') {
      elements.push_back(current);
      current.clear();
      continue;
    }
    current += c;
  }
  if (!current.empty()) elements.push_back(current);
  return elements;
}

// The first single-quoted string after `key` in `text` (gnuplot's '' unescaped).
std::optional<std::string> quoted_after(const std::string& text, const std::string& key) {
  const std::size_t at = text.find(key);
  if (at == std::string::npos) return std::nullopt;
  const std::size_t open = text.find('\'', at + key.size());
  if (open == std::string::npos) return std::nullopt;
  std::string value;
  for (std::size_t k = open + 1; k < text.size(); ++k) {
    if (text[k] == '\'') {
      if (k + 1 < text.size() && text[k + 1] == '\'') {
        value += '\'';
        ++k;
        continue;
      }
      return value;
    }
    value += text[k];
  }
  return std::nullopt;
}

struct Range {
  std::optional<double> low, high;
};

// "[a:b]" after `set xrange`: '*' or an expression leaves that end unknown.
Range parse_range(const std::string& line) {
  Range range;
  const std::size_t open = line.find('['), colon = line.find(':', open), close = line.find(']');
  if (open == std::string::npos || colon == std::string::npos || close == std::string::npos) {
    return range;
  }
  const auto number = [](const std::string& text) -> std::optional<double> {
    try {
      std::size_t used = 0;
      const double value = std::stod(text, &used);
      if (used == text.size()) return value;
    } catch (const std::exception&) {
    }
    return std::nullopt;
  };
  range.low = number(line.substr(open + 1, colon - open - 1));
  range.high = number(line.substr(colon + 1, close - colon - 1));
  return range;
}

}  // namespace

std::string xml_problem(const std::string& svg) {
  std::vector<std::string> open;
  int roots = 0;
  for (std::size_t k = svg.find('<'); k != std::string::npos; k = svg.find('<', k + 1)) {
    const auto skip_to = [&](const char* end) -> bool {
      const std::size_t found = svg.find(end, k);
      if (found == std::string::npos) return false;
      k = found;
      return true;
    };
    if (svg.compare(k, 4, "<!--") == 0) {
      if (!skip_to("-->")) return "unterminated comment";
      continue;
    }
    if (svg.compare(k, 9, "<![CDATA[") == 0) {
      if (!skip_to("]]>")) return "unterminated CDATA";
      continue;
    }
    if (svg.compare(k, 2, "<?") == 0) {
      if (!skip_to("?>")) return "unterminated processing instruction";
      continue;
    }
    if (svg.compare(k, 2, "<!") == 0) {
      if (!skip_to(">")) return "unterminated declaration";
      continue;
    }
    if (svg.compare(k, 2, "</") == 0) {
      const std::string name = name_at(svg, k + 2);
      if (open.empty() || open.back() != name) return "</" + name + "> closes nothing open";
      open.pop_back();
      if (!skip_to(">")) return "unterminated </" + name;
      continue;
    }
    const std::string name = name_at(svg, k + 1);
    if (name.empty()) return "a '<' without an element name";
    // Attributes: quoted values may hold '>'.
    std::size_t j = k + 1 + name.size();
    char quote = 0;
    for (; j < svg.size(); ++j) {
      if (quote) {
        if (svg[j] == quote) quote = 0;
      } else if (svg[j] == '"' || svg[j] == '\'') {
        quote = svg[j];
      } else if (svg[j] == '>') {
        break;
      }
    }
    if (j >= svg.size()) return "unterminated <" + name;
    if (open.empty()) ++roots;
    if (svg[j - 1] != '/') open.push_back(name);
    k = j;
  }
  if (!open.empty()) return "<" + open.back() + "> never closed";
  if (roots != 1) return std::to_string(roots) + " root elements";
  return "";
}

std::vector<std::string> values_outside_axes(const Figure& figure) {
  std::map<std::string, const std::string*> files;
  for (const DataFile& data : figure.data) files[data.name] = &data.content;
  std::vector<std::string> problems;
  Range x, y;
  for (const std::string& line : script_lines(figure.script)) {
    if (line.rfind("set xrange", 0) == 0) x = parse_range(line);
    if (line.rfind("set yrange", 0) == 0) y = parse_range(line);
    if (line.rfind("set autoscale", 0) == 0) x = y = Range{};
    if (line.rfind("plot ", 0) != 0) continue;
    for (const std::string& element : plot_elements(line.substr(5))) {
      const std::optional<std::string> file = quoted_after(element, "");
      if (!file || !files.count(*file) || element.find("using") == std::string::npos) continue;
      int cx = 0, cy = 0;
      if (std::sscanf(element.c_str() + element.find("using") + 5, " %d:%d", &cx, &cy) != 2) {
        continue;
      }
      std::istringstream rows(*files.at(*file));
      int row = 0;
      for (std::string text; std::getline(rows, text);) {
        ++row;
        std::istringstream fields(text);
        std::vector<std::string> values;
        for (std::string field; fields >> field;) values.push_back(field);
        for (const auto& [column, range, axis] : {std::tuple{cx, x, "x"}, std::tuple{cy, y, "y"}}) {
          if (column < 1 || static_cast<std::size_t>(column) > values.size()) continue;
          double value = 0.0;
          try {
            value = std::stod(values[static_cast<std::size_t>(column - 1)]);
          } catch (const std::exception&) {
            continue;  // a label's text or a missing value
          }
          if (!std::isfinite(value)) continue;
          const double tolerance = 1e-9 * std::max(1.0, std::abs(value));
          if ((range.low && value < *range.low - tolerance) ||
              (range.high && value > *range.high + tolerance)) {
            problems.push_back(figure.name + ": " + *file + " row " + std::to_string(row) + ": " +
                               axis + " = " + values[static_cast<std::size_t>(column - 1)] +
                               " outside the axis");
          }
        }
      }
    }
  }
  return problems;
}

std::vector<std::string> shared_legend_colours(const Figure& figure) {
  std::map<std::string, std::string> title_of_colour;
  std::vector<std::string> problems;
  for (const std::string& line : script_lines(figure.script)) {
    if (line.rfind("plot ", 0) != 0) continue;
    for (const std::string& element : plot_elements(line.substr(5))) {
      if (element.find("notitle") != std::string::npos) continue;
      const std::optional<std::string> title = quoted_after(element, " title ");
      const std::optional<std::string> colour = quoted_after(element, "lc rgb ");
      if (!title || !colour) continue;
      const auto [entry, added] = title_of_colour.emplace(*colour, *title);
      if (!added && entry->second != *title) {
        problems.push_back(figure.name + ": '" + entry->second + "' and '" + *title +
                           "' share the colour " + *colour);
      }
    }
  }
  return problems;
}

}  // namespace abcirl::report::figure_checks
