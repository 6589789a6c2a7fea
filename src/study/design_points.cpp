#include "jumpopt/study/design_points.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>
#include <regex>
#include <set>

#include <fmt/format.h>
#include <boost/random/sobol.hpp>

#include "jumpopt/files/csv_table.hpp"
#include "jumpopt/input_error.hpp"
#include "jumpopt/io/names.hpp"
#include "jumpopt/io/number_text.hpp"
#include "jumpopt/io/text.hpp"
#include "jumpopt/trajopt/sweep.hpp"

namespace jumpopt::study {

namespace {

constexpr std::size_t kMaxGridPoints = 1000000;
constexpr int kMaxSamplePoints = 100000;
/// The points file's own format line (optional: people write these files by hand).
constexpr files::Format kStudyPointsCsv{"jumpopt-study-points", 1};

void checkDistinct(const std::vector<std::string>& names, const std::string& option) {
  std::set<std::string> seen;
  for (const std::string& n : names)
    if (!seen.insert(n).second)
      throw InputError(option, n, "names a parameter twice: give each parameter once");
}

/// A uniform double in [0, 1) from the generator's 53 high bits: the same on every platform.
double unit(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

/// A uniform index in [0, n) (n small: the modulo bias, below n / 2^64, is nothing here).
std::size_t below(std::mt19937_64& rng, std::size_t n) {
  return static_cast<std::size_t>(rng() % n);
}

/// Fisher-Yates with our own index draw (std::shuffle's is implementation-defined).
std::vector<std::size_t> permutation(std::mt19937_64& rng, std::size_t n) {
  std::vector<std::size_t> p(n);
  std::iota(p.begin(), p.end(), 0);
  for (std::size_t i = n; i > 1; --i) std::swap(p[i - 1], p[below(rng, i)]);
  return p;
}

std::vector<std::vector<double>> latinHypercube(int count, std::size_t sides,
                                                std::mt19937_64& rng) {
  const std::size_t n = static_cast<std::size_t>(count);
  std::vector<std::vector<double>> u(n, std::vector<double>(sides));
  for (std::size_t d = 0; d < sides; ++d) {
    const std::vector<std::size_t> strata = permutation(rng, n);
    for (std::size_t i = 0; i < n; ++i)
      u[i][d] = (static_cast<double>(strata[i]) + unit(rng)) / static_cast<double>(n);
  }
  return u;
}

std::vector<std::vector<double>> rotatedSobol(int count, std::size_t sides, std::mt19937_64& rng) {
  boost::random::sobol sobol(sides);
  std::vector<double> shift(sides);
  for (double& s : shift) s = unit(rng);
  std::vector<std::vector<double>> u(static_cast<std::size_t>(count), std::vector<double>(sides));
  // Boost's sequence starts after the origin, Sobol's point 0: the origin is put first, so that
  // the first 2^k points are the balanced net (one point in each of 2^k strata of each side).
  for (std::size_t d = 0; d < sides; ++d) u[0][d] = shift[d];
  for (std::size_t i = 1; i < u.size(); ++i)
    for (std::size_t d = 0; d < sides; ++d) {
      const double x = static_cast<double>(sobol()) * 0x1.0p-64 + shift[d];
      u[i][d] = x - std::floor(x);
    }
  return u;
}

}  // namespace

const char* toString(StudyKind kind) {
  switch (kind) {
    case StudyKind::Grid:
      return "grid";
    case StudyKind::Sample:
      return "sample";
    case StudyKind::List:
      return "list";
  }
  return "grid";
}

StudyPoints gridStudy(const std::vector<std::string>& varies) {
  if (varies.empty())
    throw InputError("--vary", "",
                     "expected at least one NAME=START:STOP:STEP (or --sample, --points)");
  StudyPoints out;
  out.kind = StudyKind::Grid;
  std::size_t total = 1;
  for (const std::string& vary : varies) {
    const trajopt::SweepSpec spec = trajopt::parseSweepSpec(vary);
    out.names.push_back(spec.parameter);
    out.axes.push_back(spec.values);
    total *= spec.values.size();
    if (total > kMaxGridPoints)
      throw InputError("--vary", vary,
                       fmt::format("the grid has more than {} points: use --sample",
                                   kMaxGridPoints));
  }
  checkDistinct(out.names, "--vary");
  // Serpentine: digit i of the point counter runs backwards when the counter of the digits
  // before it is odd. Each step then changes one digit by one, the others stay.
  const std::size_t d = out.axes.size();
  for (std::size_t k = 0; k < total; ++k) {
    std::vector<std::size_t> digit(d);
    std::size_t rest = k;
    for (std::size_t i = d; i-- > 0;) {
      digit[i] = rest % out.axes[i].size();
      rest /= out.axes[i].size();
    }
    std::vector<double> point(d);
    std::size_t prefix = 0;  // the counter of the digits before i
    for (std::size_t i = 0; i < d; ++i) {
      const std::size_t n = out.axes[i].size();
      const std::size_t g = prefix % 2 == 1 ? n - 1 - digit[i] : digit[i];
      point[i] = out.axes[i][g];
      prefix = prefix * n + digit[i];
    }
    out.values.push_back(std::move(point));
  }
  return out;
}

BoxSide parseBoxSide(const std::string& text) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0) throw InputError("--box", text, "expected NAME=LO:HI");
  BoxSide side;
  side.name = io::trim(text.substr(0, eq));
  const std::vector<std::string> parts = io::split(text.substr(eq + 1), ':');
  const auto lo = parts.size() == 2 ? io::parseFiniteNumber(io::trim(parts[0])) : std::nullopt;
  const auto hi = parts.size() == 2 ? io::parseFiniteNumber(io::trim(parts[1])) : std::nullopt;
  if (!lo || !hi || !(*lo < *hi))
    throw InputError("--box", text, "expected NAME=LO:HI with finite LO < HI");
  side.low = *lo;
  side.high = *hi;
  return side;
}

SampleMethod parseSampleMethod(const std::string& text) {
  if (text == "lhs") return SampleMethod::LatinHypercube;
  if (text == "sobol") return SampleMethod::Sobol;
  throw InputError("--method", text, "expected lhs or sobol");
}

StudyPoints sampleStudy(int count, const std::vector<BoxSide>& box, std::uint64_t seed,
                        SampleMethod method) {
  if (count < 1 || count > kMaxSamplePoints)
    throw InputError("--sample", fmt::format("{}", count),
                     fmt::format("expected a number of points from 1 to {}", kMaxSamplePoints));
  if (box.empty()) throw InputError("--box", "", "expected at least one NAME=LO:HI with --sample");
  StudyPoints out;
  out.kind = StudyKind::Sample;
  for (const BoxSide& side : box) out.names.push_back(side.name);
  checkDistinct(out.names, "--box");
  const std::size_t sides = box.size();
  if (method == SampleMethod::Sobol && sides > 20)
    throw InputError("--box", "", "expected at most 20 sides for a Sobol sample");
  std::mt19937_64 rng(seed);
  const auto u = method == SampleMethod::Sobol ? rotatedSobol(count, sides, rng)
                                               : latinHypercube(count, sides, rng);
  for (const auto& point : u) {
    std::vector<double> x(sides);
    for (std::size_t d = 0; d < sides; ++d)
      x[d] = box[d].low + point[d] * (box[d].high - box[d].low);
    out.values.push_back(std::move(x));
  }
  chainOrder(out);
  return out;
}

StudyPoints readStudyPoints(const std::string& path) {
  std::string text = io::readTextFile(path);
  // The format line is optional; the reader wants one, so it is added, and the line numbers of
  // its errors are then the file's plus one.
  const bool added = text.rfind("# format:", 0) != 0;
  if (added) text = files::csvFormatLine(kStudyPointsCsv) + text;
  files::CsvTable table;
  try {
    table = files::parseCsvTable(text, kStudyPointsCsv, path);
  } catch (const InputError& e) {
    std::smatch line;
    const std::string field = e.field();
    if (!added || !std::regex_search(field, line, std::regex("^line ([0-9]+)"))) throw;
    throw InputError(e.file(),
                     fmt::format("line {}{}", std::stoi(line[1]) - 1, line.suffix().str()),
                     e.message());
  }
  StudyPoints out;
  out.kind = StudyKind::List;
  out.names = table.names;
  if (table.rows == 0) throw InputError(path, "", "expected at least one row of parameter values");
  for (std::size_t r = 0; r < table.rows; ++r) {
    std::vector<double> point;
    for (const std::string& name : table.names) {
      const double v = table.numbers.at(name)[r];
      if (!std::isfinite(v))
        throw InputError(path, fmt::format("row {}, column {}", r + 1, name),
                         "expected a finite number");
      point.push_back(v);
    }
    out.values.push_back(std::move(point));
  }
  chainOrder(out);
  return out;
}

ScaledDistance::ScaledDistance(const StudyPoints& points) {
  const std::size_t d = points.names.size();
  scale_.assign(d, 0.0);
  for (std::size_t i = 0; i < d; ++i) {
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (const auto& p : points.values) {
      lo = std::min(lo, p[i]);
      hi = std::max(hi, p[i]);
    }
    scale_[i] = hi > lo ? 1.0 / (hi - lo) : 0.0;
  }
}

double ScaledDistance::operator()(const std::vector<double>& a,
                                  const std::vector<double>& b) const {
  double sum = 0.0;
  for (std::size_t i = 0; i < scale_.size(); ++i) {
    const double t = (a[i] - b[i]) * scale_[i];
    sum += t * t;
  }
  return std::sqrt(sum);
}

void chainOrder(StudyPoints& points) {
  const std::size_t n = points.size();
  if (n < 2) return;
  const ScaledDistance distance(points);
  std::vector<double> corner(points.names.size(), std::numeric_limits<double>::infinity());
  for (const auto& p : points.values)
    for (std::size_t i = 0; i < p.size(); ++i) corner[i] = std::min(corner[i], p[i]);
  std::vector<bool> visited(n, false);
  std::vector<std::vector<double>> ordered;
  const std::vector<double>* from = &corner;
  for (std::size_t step = 0; step < n; ++step) {
    std::size_t best = n;
    double best_distance = std::numeric_limits<double>::infinity();
    for (std::size_t j = 0; j < n; ++j) {
      if (visited[j]) continue;
      const double dj = distance(*from, points.values[j]);
      if (dj < best_distance) {
        best = j;
        best_distance = dj;
      }
    }
    visited[best] = true;
    ordered.push_back(points.values[best]);
    from = &ordered.back();
  }
  points.values = std::move(ordered);
}

}  // namespace jumpopt::study
