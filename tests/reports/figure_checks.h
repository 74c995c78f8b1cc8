#pragma once

// Checks of a rendered figure (the report's own figure writer, reports/src/gnuplot.cpp): that the
// SVG is well-formed XML, that every plotted data file lies inside the ranges its panel sets,
// and that no two legend entries share a colour.

#include <string>
#include <vector>

#include <abcirl/report/gnuplot.h>

namespace abcirl::report::figure_checks {

/// Empty when `svg` is well-formed XML with one root element; else what is wrong.
std::string xml_problem(const std::string& svg);

/// Every value of the data files the script plots, in the columns its `using i:j` names,
/// that lies outside the x or y range set for that plot (ranges set with `set xrange [a:b]`
/// / `set yrange`; autoscaled axes cover their data by construction), as messages.
std::vector<std::string> values_outside_axes(const Figure& figure);

/// Pairs of legend entries (plot elements with a title) of different titles with one colour.
std::vector<std::string> shared_legend_colours(const Figure& figure);

}  // namespace abcirl::report::figure_checks
