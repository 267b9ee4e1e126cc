#include "reports/Fig7Report.h"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>

#include "reports/LinePlot.h"

namespace cairn::reports {
namespace {

using geometry::Algorithm;

std::string fixed(double v, int digits) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(digits) << v;
  return s.str();
}

std::string name(Algorithm a) { return std::string(geometry::toString(a)); }

// The figures of the complete runs only: an incomplete run stopped early (or the simulator
// refused it), so its counts are not those of a build of the design.
std::vector<double> stepsOf(const Fig7Series& s) {
  std::vector<double> v;
  for (const auto& r : s.runs)
    if (r.complete) v.push_back(static_cast<double>(r.steps));
  return v;
}
std::vector<double> ticksOf(const Fig7Series& s) {
  std::vector<double> v;
  for (const auto& r : s.runs)
    if (r.complete) v.push_back(static_cast<double>(r.ticks));
  return v;
}
std::vector<double> sitesOf(const Fig7Series& s) {
  std::vector<double> v;
  for (const auto& r : s.runs)
    if (r.complete) v.push_back(static_cast<double>(r.maxSites));
  return v;
}

// Mean of steps (or sites) of `a` at `size`; NaN when absent.
double meanSteps(const Fig7Data& d, int size, Algorithm a) {
  const auto* s = d.find(size, a);
  return s ? summarize(stepsOf(*s)).mean : std::nan("");
}
double meanSites(const Fig7Data& d, int size, Algorithm a) {
  const auto* s = d.find(size, a);
  return s ? summarize(sitesOf(*s)).mean : std::nan("");
}

double meanTicks(const Fig7Data& d, int size, Algorithm a) {
  const auto* s = d.find(size, a);
  return s ? summarize(ticksOf(*s)).mean : std::nan("");
}

bool has(const Fig7Data& d, Algorithm a) {
  const auto& as = d.settings.algorithms;
  return std::find(as.begin(), as.end(), a) != as.end();
}

// How many sizes a per-size predicate holds at, as "k of m sizes (fails at 4, 6)".
template <class Pred>
std::string perSize(const Fig7Data& d, Pred pred) {
  int k = 0;
  std::string fails;
  for (int n : d.settings.sizes) {
    if (pred(n)) {
      ++k;
    } else {
      fails += (fails.empty() ? "" : ", ") + std::to_string(n);
    }
  }
  std::string s = std::to_string(k) + " of " + std::to_string(d.settings.sizes.size()) + " sizes";
  if (!fails.empty()) s += " (not at " + fails + ")";
  return s;
}

PlotSeries plotSeries(const Fig7Data& d, Algorithm a, bool steps) {
  PlotSeries p;
  p.name = name(a) + " (" + std::string(toString(d.settings.markerFor(a))) + " marker)";
  for (int n : d.settings.sizes) {
    const auto* s = d.find(n, a);
    const Summary m = summarize(s ? (steps ? stepsOf(*s) : sitesOf(*s)) : std::vector<double>{});
    p.y.push_back(m.mean);
    p.lo.push_back(m.min);
    p.hi.push_back(m.max);
  }
  return p;
}

LinePlot basePlot(const Fig7Data& d) {
  LinePlot p;
  p.xLabel = "side length of the square (blocks)";
  for (int n : d.settings.sizes) p.x.push_back(n);
  p.note = "means of " + std::to_string(d.settings.runs) + " runs, " +
           std::to_string(d.settings.robots) + " robots; error bars: min to max over the runs";
  return p;
}

}  // namespace

std::string_view toString(Fig7Marker m) { return m == Fig7Marker::Corner ? "corner" : "centre"; }

Fig7Marker defaultMarker(Algorithm a) {
  return a == Algorithm::A1A ? Fig7Marker::Corner : Fig7Marker::Centre;
}

Fig7Marker Fig7Settings::markerFor(Algorithm a) const {
  if (a == Algorithm::A1A || !marker) return defaultMarker(a);
  return *marker;
}

geometry::ShapeMap fig7Square(int n, Fig7Marker m) {
  // Marker position counted from the south-west corner (0, 0) of the square.
  const int mx = m == Fig7Marker::Corner ? 0 : n / 2;
  const int my = m == Fig7Marker::Corner ? n - 1 : (n - 1) / 2;
  std::vector<geometry::Cell> cells;
  cells.reserve(static_cast<std::size_t>(n) * n);
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) cells.push_back({x - mx, y - my});
  geometry::ShapeHeader h;
  h.name = "fig7-square-" + std::to_string(n) + "-" + std::string(toString(m));
  if (m == Fig7Marker::Corner) h.markerEdge = geometry::Direction::North;
  return geometry::ShapeMap(std::move(cells), h);
}

const Fig7Series* Fig7Data::find(int size, Algorithm a) const {
  for (const auto& s : series)
    if (s.size == size && s.algorithm == a) return &s;
  return nullptr;
}

Summary summarize(const std::vector<double>& values) {
  Summary s;
  if (values.empty()) {
    s.mean = s.sd = s.min = s.max = std::nan("");
    return s;
  }
  s.min = *std::min_element(values.begin(), values.end());
  s.max = *std::max_element(values.begin(), values.end());
  double sum = 0;
  for (double v : values) sum += v;
  s.mean = sum / values.size();
  if (values.size() > 1) {
    double sq = 0;
    for (double v : values) sq += (v - s.mean) * (v - s.mean);
    s.sd = std::sqrt(sq / (values.size() - 1));
  }
  return s;
}

std::vector<Finding> checkFindings(const Fig7Data& d) {
  std::vector<Finding> out;
  if (d.settings.sizes.empty()) return out;
  const int last = d.settings.sizes.back(), first = d.settings.sizes.front();
  const std::string atLast = "at side " + std::to_string(last);
  const bool all4 = has(d, Algorithm::A1A) && has(d, Algorithm::A1B) && has(d, Algorithm::A1C) &&
                    has(d, Algorithm::A2);

  // (a) "Robots using identical, inert blocks travel an order of magnitude further along the
  // structure than those using communicating blocks": the ratio 1A / 2 within 5..20 (about ten).
  {
    Finding f{"a", "1A travels about an order of magnitude further than 2 (steps ratio 5 to 20)",
              std::nullopt, ""};
    if (has(d, Algorithm::A1A) && has(d, Algorithm::A2)) {
      const auto ratio = [&](int n) {
        return meanSteps(d, n, Algorithm::A1A) / meanSteps(d, n, Algorithm::A2);
      };
      const double r = ratio(last);
      f.holds = r >= 5 && r <= 20;
      f.detail = "ratio " + fixed(r, 1) + " " + atLast + "; within 5..20 at " +
                 perSize(d, [&](int n) { return ratio(n) >= 5 && ratio(n) <= 20; });
    }
    out.push_back(f);
  }
  // (b) "... with the labeled approaches falling in between."
  {
    Finding f{"b", "1B and 1C steps lie between those of 2 and 1A", std::nullopt, ""};
    if (all4) {
      const auto between = [&](int n) {
        const double lo = meanSteps(d, n, Algorithm::A2), hi = meanSteps(d, n, Algorithm::A1A);
        const double b = meanSteps(d, n, Algorithm::A1B), c = meanSteps(d, n, Algorithm::A1C);
        return lo <= b && b <= hi && lo <= c && c <= hi;
      };
      f.holds = between(last);
      f.detail = "2 " + fixed(meanSteps(d, last, Algorithm::A2), 0) + " <= 1B " +
                 fixed(meanSteps(d, last, Algorithm::A1B), 0) + ", 1C " +
                 fixed(meanSteps(d, last, Algorithm::A1C), 0) + " <= 1A " +
                 fixed(meanSteps(d, last, Algorithm::A1A), 0) + " " + atLast + "; holds at " +
                 perSize(d, between);
    }
    out.push_back(f);
  }
  // (c) "Labeled blocks allow many more simultaneous attachment sites, with no significant
  // difference between the static and writable variants"; 1A: "only a few sites".
  {
    Finding f{"c", "1B and 1C max sites about equal (within 25%); 1A few (at most half of either)",
              std::nullopt, ""};
    if (all4) {
      const auto ok = [&](int n) {
        const double a = meanSites(d, n, Algorithm::A1A), b = meanSites(d, n, Algorithm::A1B),
                     c = meanSites(d, n, Algorithm::A1C);
        return std::abs(b - c) <= 0.25 * std::max(b, c) && a <= 0.5 * std::min(b, c);
      };
      f.holds = ok(last);
      f.detail = "1A " + fixed(meanSites(d, last, Algorithm::A1A), 1) + ", 1B " +
                 fixed(meanSites(d, last, Algorithm::A1B), 1) + ", 1C " +
                 fixed(meanSites(d, last, Algorithm::A1C), 1) + " " + atLast + "; holds at " +
                 perSize(d, ok);
    }
    out.push_back(f);
  }
  // (d) "With communicating blocks ... the maximum number of sites simultaneously available for
  // attachment [is] much greater still ... [and] grows with the size of the structure."
  {
    Finding f{"d",
              "2 allows many more sites than 1B/1C (at least 1.5x) and its count grows with size",
              std::nullopt, ""};
    if (has(d, Algorithm::A2) && has(d, Algorithm::A1B) && has(d, Algorithm::A1C)) {
      const auto more = [&](int n) {
        return meanSites(d, n, Algorithm::A2) >=
               1.5 * std::max(meanSites(d, n, Algorithm::A1B), meanSites(d, n, Algorithm::A1C));
      };
      // Growing: larger at the largest size than at the smallest, and not shrinking between
      // more than a quarter of consecutive sizes.
      int pairs = 0, shrinking = 0;
      for (std::size_t i = 1; i < d.settings.sizes.size(); ++i, ++pairs)
        if (meanSites(d, d.settings.sizes[i], Algorithm::A2) <
            meanSites(d, d.settings.sizes[i - 1], Algorithm::A2))
          ++shrinking;
      const double s0 = meanSites(d, first, Algorithm::A2), s1 = meanSites(d, last, Algorithm::A2);
      const bool grows = pairs > 0 && s1 > s0 && shrinking * 4 <= pairs;
      f.holds = more(last) && grows;
      f.detail =
          "2: " + fixed(meanSites(d, last, Algorithm::A2), 1) + " " + atLast + " vs 1B/1C " +
          fixed(std::max(meanSites(d, last, Algorithm::A1B), meanSites(d, last, Algorithm::A1C)),
                1) +
          "; 1.5x more at " + perSize(d, more) + "; from " + fixed(s0, 1) + " at side " +
          std::to_string(first) + " to " + fixed(s1, 1) + ", shrinking in " +
          std::to_string(shrinking) + " of " + std::to_string(pairs) + " steps";
    }
    out.push_back(f);
  }
  // (e) Sec. V, Performance: "Construction with Alg. 1B will always build a given structure as
  // fast or faster than with Alg. 1A; Alg. 1C will always be as fast or faster than Alg. 1B, and
  // Alg. 2 faster than Alg. 1C." Speed is the time to completion: mean ticks.
  {
    Finding f{"e", "construction time (mean ticks) 1A >= 1B >= 1C > 2 (Sec. V, Performance)",
              std::nullopt, ""};
    if (all4) {
      const auto ordered = [&](int n) {
        const double a = meanTicks(d, n, Algorithm::A1A), b = meanTicks(d, n, Algorithm::A1B),
                     c = meanTicks(d, n, Algorithm::A1C), two = meanTicks(d, n, Algorithm::A2);
        return a >= b && b >= c && c > two;
      };
      f.holds = ordered(last);
      f.detail = "1A " + fixed(meanTicks(d, last, Algorithm::A1A), 0) + ", 1B " +
                 fixed(meanTicks(d, last, Algorithm::A1B), 0) + ", 1C " +
                 fixed(meanTicks(d, last, Algorithm::A1C), 0) + ", 2 " +
                 fixed(meanTicks(d, last, Algorithm::A2), 0) + " " + atLast + "; holds at " +
                 perSize(d, ordered);
    }
    out.push_back(f);
  }
  return out;
}

std::vector<std::string> incompleteRuns(const Fig7Data& d) {
  std::vector<std::string> out;
  for (const auto& s : d.series)
    for (const auto& r : s.runs)
      if (!r.complete)
        out.push_back("size " + std::to_string(s.size) + ", " + name(s.algorithm) + ", seed " +
                      std::to_string(r.seed) +
                      (r.endReason.empty() ? "" : " (" + r.endReason + ")"));
  return out;
}

std::string fig7Csv(const Fig7Data& d) {
  std::ostringstream csv;
  csv << "size,algorithm,marker,run,seed,steps,max_sites,ticks,blocks_attached,messages,"
         "lost_robots,complete,end_reason\n";
  for (const auto& s : d.series)
    for (std::size_t i = 0; i < s.runs.size(); ++i) {
      const auto& r = s.runs[i];
      // end_reason is free text: quote it, doubling any quote (RFC 4180).
      std::string reason;
      for (char c : r.endReason) reason += c == '"' ? std::string("\"\"") : std::string(1, c);
      csv << s.size << "," << name(s.algorithm) << ","
          << toString(d.settings.markerFor(s.algorithm)) << "," << i << "," << r.seed << ","
          << r.steps << "," << r.maxSites << "," << r.ticks << "," << r.blocksAttached << ","
          << r.messages << "," << r.lostRobots << "," << (r.complete ? "true" : "false") << ",\""
          << reason << "\"\n";
    }
  return csv.str();
}

nlohmann::json fig7Json(const Fig7Data& d) {
  nlohmann::json doc;
  doc["sizes"] = d.settings.sizes;
  doc["algorithms"] = nlohmann::json::object();
  for (Algorithm a : d.settings.algorithms) {
    nlohmann::json j;
    std::vector<double> ticks, steps, sites, stepsSd, sitesSd, stepsMin, stepsMax, sitesMin,
        sitesMax;
    std::vector<int> complete;
    for (int n : d.settings.sizes) {
      const auto* s = d.find(n, a);
      const Summary st = summarize(s ? stepsOf(*s) : std::vector<double>{});
      const Summary si = summarize(s ? sitesOf(*s) : std::vector<double>{});
      steps.push_back(st.mean);
      sites.push_back(si.mean);
      ticks.push_back(summarize(s ? ticksOf(*s) : std::vector<double>{}).mean);
      stepsSd.push_back(st.sd);
      sitesSd.push_back(si.sd);
      stepsMin.push_back(st.min);
      stepsMax.push_back(st.max);
      sitesMin.push_back(si.min);
      sitesMax.push_back(si.max);
      complete.push_back(
          s ? static_cast<int>(std::count_if(s->runs.begin(), s->runs.end(),
                                             [](const auto& r) { return r.complete; }))
            : 0);
    }
    j["steps"] = steps;
    j["max_sites"] = sites;
    j["steps_sd"] = stepsSd;
    j["max_sites_sd"] = sitesSd;
    j["steps_min"] = stepsMin;
    j["steps_max"] = stepsMax;
    j["max_sites_min"] = sitesMin;
    j["max_sites_max"] = sitesMax;
    j["ticks"] = ticks;
    j["complete"] = complete;
    j["marker"] = std::string(toString(d.settings.markerFor(a)));
    doc["algorithms"][name(a)] = j;
  }
  doc["runs"] = d.settings.runs;
  doc["robots"] = d.settings.robots;
  doc["seed"] = d.settings.seed;
  doc["semantics"] = d.semantics;
  doc["findings"] = nlohmann::json::array();
  for (const auto& f : checkFindings(d))
    doc["findings"].push_back({{"id", f.id},
                               {"claim", f.claim},
                               {"holds", f.holds ? nlohmann::json(*f.holds) : nlohmann::json()},
                               {"detail", f.detail}});
  return doc;
}

std::string fig7Text(const Fig7Data& d) {
  std::ostringstream out;
  out << "Fig. 7: " << d.settings.robots << " robots, " << d.settings.runs
      << " runs per size (seeds " << d.settings.seed << ".."
      << d.settings.seed + d.settings.runs - 1 << "), semantics: " << d.semantics << "\n";
  out << "markers:";
  for (Algorithm a : d.settings.algorithms)
    out << " " << name(a) << " " << toString(d.settings.markerFor(a))
        << (a == Algorithm::A1A ? " (edge north)" : "");
  out << "\n\nmean total perimeter steps (sd)\n";
  enum class Column { Steps, Sites, Ticks };
  const auto table = [&](Column what) {
    out << std::setw(5) << "side";
    for (Algorithm a : d.settings.algorithms) out << std::setw(20) << name(a);
    out << "\n";
    for (int n : d.settings.sizes) {
      out << std::setw(5) << n;
      for (Algorithm a : d.settings.algorithms) {
        const auto* s = d.find(n, a);
        const Summary m = summarize(!s                      ? std::vector<double>{}
                                    : what == Column::Steps ? stepsOf(*s)
                                    : what == Column::Sites ? sitesOf(*s)
                                                            : ticksOf(*s));
        const int digits = what == Column::Sites ? 1 : 0;
        out << std::setw(20)
            << (std::isnan(m.mean) ? std::string("-")
                                   : fixed(m.mean, digits) + " (" + fixed(m.sd, digits) + ")");
      }
      out << "\n";
    }
  };
  table(Column::Steps);
  out << "\nmean maximum simultaneous attachment sites (sd)\n";
  table(Column::Sites);
  out << "\nmean ticks to completion (sd)\n";
  table(Column::Ticks);
  out << "\nthe paper's findings:\n";
  for (const auto& f : checkFindings(d))
    out << "  (" << f.id << ") "
        << (!f.holds   ? "SKIP"
            : *f.holds ? "PASS"
                       : "FAIL")
        << "  " << f.claim << "\n        "
        << (f.holds ? f.detail : "needs the algorithms it compares") << "\n";
  const auto bad = incompleteRuns(d);
  out << "\nincomplete runs: " << bad.size() << "\n";
  for (const auto& b : bad) out << "  " << b << "\n";
  return out.str();
}

std::string fig7StepsSvg(const Fig7Data& d) {
  LinePlot p = basePlot(d);
  p.title = "Total steps along the structure perimeter";
  p.yLabel = "perimeter steps (all robots, log scale)";
  p.logY = true;
  for (Algorithm a : d.settings.algorithms) p.series.push_back(plotSeries(d, a, true));
  return renderLinePlot(p);
}

std::string fig7SitesSvg(const Fig7Data& d) {
  LinePlot p = basePlot(d);
  p.title = "Maximum simultaneous attachment sites";
  p.yLabel = "sites where attachment is permitted";
  for (Algorithm a : d.settings.algorithms) p.series.push_back(plotSeries(d, a, false));
  return renderLinePlot(p);
}

}  // namespace cairn::reports
