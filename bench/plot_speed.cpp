// The speed plot of docs/SPEED.md: time against N on log-log axes from hps_bench_speed's CSV
// (total wall time and clustering), the paper's Table 1 (total and clustering, one thread,
// Intel Core 2, about 2008), the targets, and an N^1 guide line; the exponent of our total
// time between 100k and 2.2M points (least squares on log-log) in the legend and on stdout,
// with a Markdown table of the CSV for the docs.
//
//   hps_bench_plot --csv bench/results/speed.csv --png docs/images/speed.png
//                  [--width 1100] [--height 750] [--fit-min 100000] [--fit-max 2200000]
//                  [--markdown]
//
// Rendering needs an OpenGL context: run it under `xvfb-run -a` on a machine without a
// display.
#include <vtkAxis.h>
#include <vtkChartLegend.h>
#include <vtkChartXY.h>
#include <vtkContextScene.h>
#include <vtkContextView.h>
#include <vtkDoubleArray.h>
#include <vtkNew.h>
#include <vtkPNGWriter.h>
#include <vtkPen.h>
#include <vtkPlot.h>
#include <vtkPlotPoints.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkSmartPointer.h>
#include <vtkStringArray.h>
#include <vtkTable.h>
#include <vtkTextProperty.h>
#include <vtkWindowToImageFilter.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "bench_args.h"

namespace {

/// The paper's Table 1 (PAPER_NOTES.md): points, clustering seconds, total seconds.
struct PaperRow
{
  double points, clustering, total;
};
const PaperRow kPaperTable[] = {
  { 10000, 0.90, 1.17 },    { 20776, 1.95, 2.59 },    { 98556, 12.9, 15.81 },
  { 293672, 36.64, 48.39 }, { 334511, 38.25, 49.48 }, { 353334, 43.8, 55.97 },
  { 533746, 63.3, 83.77 },  { 606542, 72.88, 95.75 }, { 2187366, 281.52, 381.5 },
};

/// The targets on this machine: points, total seconds.
const std::pair<double, double> kTargets[] = { { 100000, 1.0 },
                                               { 1000000, 8.0 },
                                               { 2200000, 20.0 } };

struct Args
{
  std::string csv = "bench/results/speed.csv";
  std::string png;
  int width = 1100, height = 750;
  double fit_min = 100000, fit_max = 2200000;
  bool markdown = false;
};

/// The CSV as rows of named fields.
std::vector<std::map<std::string, std::string>>
readCsv(const std::string& path)
{
  std::ifstream in(path);
  if (!in)
    throw std::runtime_error("cannot read " + path);
  const auto fields = [](const std::string& line) {
    std::vector<std::string> out;
    std::stringstream ss(line);
    std::string f;
    while (std::getline(ss, f, ','))
      out.push_back(f);
    if (!line.empty() && line.back() == ',')
      out.emplace_back();
    return out;
  };
  std::string line;
  if (!std::getline(in, line))
    throw std::runtime_error(path + ": empty");
  const std::vector<std::string> header = fields(line);
  std::vector<std::map<std::string, std::string>> rows;
  for (int number = 2; std::getline(in, line); ++number) {
    if (line.empty())
      continue;
    const std::vector<std::string> values = fields(line);
    if (values.size() != header.size())
      throw std::runtime_error(path + ": line " + std::to_string(number) + " has " +
                               std::to_string(values.size()) + " fields, the header " +
                               std::to_string(header.size()));
    std::map<std::string, std::string> row;
    for (std::size_t i = 0; i < header.size(); ++i)
      row[header[i]] = values[i];
    rows.push_back(std::move(row));
  }
  return rows;
}

/// Least-squares slope of log(y) against log(x); NaN for fewer than two distinct x.
double
logLogSlope(const std::vector<std::pair<double, double>>& xy)
{
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  const double n = static_cast<double>(xy.size());
  for (const auto& [x, y] : xy) {
    const double lx = std::log(x), ly = std::log(y);
    sx += lx;
    sy += ly;
    sxx += lx * lx;
    sxy += lx * ly;
  }
  const double d = n * sxx - sx * sx;
  return xy.size() < 2 || d <= 0 ? std::nan("") : (n * sxy - sx * sy) / d;
}

struct Series
{
  std::string label;
  std::vector<std::pair<double, double>> xy;
  unsigned char r, g, b;
  bool line;       ///< joined by a line
  int marker;      ///< vtkPlotPoints marker style, 0 for none
  float width = 2; ///< line width
  bool dashed = false;
};

void
addSeries(vtkChartXY* chart, const Series& s)
{
  if (s.xy.empty())
    return;
  vtkNew<vtkTable> table;
  vtkNew<vtkDoubleArray> x, y;
  x->SetName("points");
  y->SetName(s.label.c_str());
  for (const auto& [px, py] : s.xy) {
    x->InsertNextValue(px);
    y->InsertNextValue(py);
  }
  table->AddColumn(x);
  table->AddColumn(y);
  // A line needs two points; one point is drawn as a marker.
  const bool line = s.line && s.xy.size() > 1;
  vtkPlot* plot = chart->AddPlot(line ? vtkChart::LINE : vtkChart::POINTS);
  plot->SetInputData(table, 0, 1);
  plot->SetColor(s.r, s.g, s.b, 255);
  plot->SetWidth(s.width);
  plot->SetLabel(s.label);
  if (s.dashed)
    plot->GetPen()->SetLineType(vtkPen::DASH_LINE);
  if (auto* points = vtkPlotPoints::SafeDownCast(plot)) {
    points->SetMarkerStyle(s.marker);
    points->SetMarkerSize(line ? 8.0f : 11.0f);
  }
}

std::string
format(const char* spec, double v)
{
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, spec, v);
  return buffer;
}

void
printMarkdown(const std::vector<std::map<std::string, std::string>>& rows)
{
  const char* columns[] = { "points",          "mode",         "runs",
                            "read_s",          "knn_s",        "normals_s",
                            "orientation_s",   "curvatures_s", "primitive_normals_s",
                            "clustering_s",    "cut_s",        "refinement_s",
                            "fitting_s",       "write_s",      "other_s",
                            "wall_s",          "cpu_s",        "peak_rss_bytes",
                            "bytes_per_point", "segments",     "status" };
  std::printf("|");
  for (const char* c : columns)
    std::printf(" %s |", c);
  std::printf("\n|");
  for (std::size_t i = 0; i < std::size(columns); ++i)
    std::printf("---|");
  std::printf("\n");
  for (const auto& row : rows) {
    std::printf("|");
    for (const char* c : columns) {
      std::string v = row.count(c) ? row.at(c) : "";
      if (std::string(c) == "peak_rss_bytes" && !v.empty())
        v = format("%.0f MiB", std::stod(v) / 1048576.0);
      else if (std::string(c).size() > 2 &&
               std::string(c).substr(std::string(c).size() - 2) == "_s" && !v.empty())
        v = format("%.3f", std::stod(v));
      std::printf(" %s |", v.c_str());
    }
    std::printf("\n");
  }
}

} // namespace

int
main(int argc, char** argv)
{
  try {
    Args args;
    hps_bench::ArgReader reader(argc, argv);
    while (reader.next()) {
      if (reader.is("--csv"))
        args.csv = reader.value();
      else if (reader.is("--png"))
        args.png = reader.value();
      else if (reader.is("--width"))
        args.width = std::stoi(reader.value());
      else if (reader.is("--height"))
        args.height = std::stoi(reader.value());
      else if (reader.is("--fit-min"))
        args.fit_min = std::stod(reader.value());
      else if (reader.is("--fit-max"))
        args.fit_max = std::stod(reader.value());
      else if (reader.is("--markdown"))
        args.markdown = true;
      else if (reader.is("-h") || reader.is("--help")) {
        std::printf("hps_bench_plot --csv FILE [--png OUT.png] [--width W] [--height H]\n"
                    "               [--fit-min N] [--fit-max N] [--markdown]\n");
        return 0;
      } else
        reader.unknown();
    }
    const auto rows = readCsv(args.csv);

    // Ours: finished runs by mode; runs that did not finish at the time they were stopped.
    std::map<std::string, Series> total, clustering;
    // CPU seconds (user + system of the child): on a shared machine the wall time grows with
    // the other processes' load, the CPU time much less.
    Series cpu{ "ours, CPU time", {}, 0, 160, 160, true, vtkPlotPoints::CIRCLE, 2, true };
    Series unfinished{
      "did not finish (time when stopped)", {}, 200, 0, 0, false, vtkPlotPoints::CROSS
    };
    std::vector<std::pair<double, double>> fit, cpu_fit;
    for (const auto& row : rows) {
      const double n = std::stod(row.at("points"));
      const double wall = std::stod(row.at("wall_s"));
      const std::string& mode = row.at("mode");
      if (row.at("status") != "ok") {
        unfinished.xy.emplace_back(n, wall);
        continue;
      }
      total[mode].xy.emplace_back(n, wall);
      clustering[mode].xy.emplace_back(n, std::max(1e-4, std::stod(row.at("clustering_s"))));
      if (mode == "default")
        cpu.xy.emplace_back(n, std::stod(row.at("cpu_s")));
      if (mode == "default" && n >= args.fit_min && n <= args.fit_max) {
        fit.emplace_back(n, wall);
        cpu_fit.emplace_back(n, std::stod(row.at("cpu_s")));
      }
    }
    const double exponent = logLogSlope(fit);
    const double cpu_exponent = logLogSlope(cpu_fit);
    std::vector<std::pair<double, double>> paper_fit;
    for (const PaperRow& p : kPaperTable)
      if (p.points >= args.fit_min * 0.95 && p.points <= args.fit_max)
        paper_fit.emplace_back(p.points, p.total);
    const double paper_exponent = logLogSlope(paper_fit);
    std::printf("fitted exponent of total wall time, %g to %g points: %.3f (%zu sizes)\n",
                args.fit_min, args.fit_max, exponent, fit.size());
    std::printf("fitted exponent of CPU time, same range: %.3f\n", cpu_exponent);
    std::printf("the paper's Table 1, same range: %.3f (%zu models)\n", paper_exponent,
                paper_fit.size());
    if (args.markdown)
      printMarkdown(rows);
    if (args.png.empty())
      return 0;

    vtkNew<vtkContextView> view;
    view->GetRenderWindow()->SetOffScreenRendering(1);
    view->GetRenderWindow()->SetSize(args.width, args.height);
    view->GetRenderer()->SetBackground(1, 1, 1);
    vtkNew<vtkChartXY> chart;
    view->GetScene()->AddItem(chart);
    chart->SetTitle("End-to-end time against points (log-log): hps_segment vs the paper");
    chart->GetTitleProperties()->SetFontSize(18);
    chart->SetShowLegend(true);
    chart->GetLegend()->SetHorizontalAlignment(vtkChartLegend::RIGHT);
    chart->GetLegend()->SetVerticalAlignment(vtkChartLegend::BOTTOM);
    chart->GetLegend()->GetLabelProperties()->SetFontSize(14);
    vtkAxis* x_axis = chart->GetAxis(vtkAxis::BOTTOM);
    vtkAxis* y_axis = chart->GetAxis(vtkAxis::LEFT);
    x_axis->SetTitle("points N");
    y_axis->SetTitle("seconds");
    for (vtkAxis* axis : { x_axis, y_axis }) {
      axis->SetLogScale(true);
      axis->GetTitleProperties()->SetFontSize(16);
      axis->GetLabelProperties()->SetFontSize(14);
    }

    // Axis ranges from every plotted value, padded by a factor on each side.
    double x_lo = 1e300, x_hi = 0, y_lo = 1e300, y_hi = 0;
    const auto extend = [&](double x, double y) {
      x_lo = std::min(x_lo, x);
      x_hi = std::max(x_hi, x);
      y_lo = std::min(y_lo, y);
      y_hi = std::max(y_hi, y);
    };

    const std::string exp_text = std::isnan(exponent)
                                     ? ""
                                     : " (fit N^" + format("%.2f", exponent) + ", " +
                                           format("%.0fk", args.fit_min / 1000) + "-" +
                                           format("%.1fM", args.fit_max / 1e6) + ")";
    std::vector<Series> series;
    for (auto& [mode, s] : total) {
      const bool ref = mode == "reference";
      s.label = (ref ? "reference Algorithm 1, total" : "ours, total wall") +
                (ref ? std::string() : exp_text);
      s.r = ref ? 120 : 0;
      s.g = ref ? 60 : 90;
      s.b = ref ? 170 : 200;
      s.line = true;
      s.marker = vtkPlotPoints::CIRCLE;
      s.width = 3;
      series.push_back(s);
      Series& c = clustering[mode];
      c.label = ref ? "reference Algorithm 1, clustering" : "ours, clustering";
      c.r = ref ? 170 : 60;
      c.g = ref ? 120 : 170;
      c.b = ref ? 220 : 240;
      c.line = true;
      c.marker = vtkPlotPoints::SQUARE;
      c.dashed = true;
      series.push_back(c);
    }
    if (!std::isnan(cpu_exponent))
      cpu.label += " (fit N^" + format("%.2f", cpu_exponent) + ")";
    series.push_back(cpu);
    Series paper_total{ "paper Table 1, total (1 thread, 2008)" +
                            (std::isnan(paper_exponent)
                                 ? std::string()
                                 : " (fit N^" + format("%.2f", paper_exponent) + ")"),
                        {},
                        210,
                        90,
                        0,
                        false,
                        vtkPlotPoints::DIAMOND };
    Series paper_clustering{ "paper Table 1, clustering", {}, 240, 170, 60, false,
                             vtkPlotPoints::PLUS };
    for (const PaperRow& p : kPaperTable) {
      paper_total.xy.emplace_back(p.points, p.total);
      paper_clustering.xy.emplace_back(p.points, p.clustering);
    }
    series.push_back(paper_total);
    series.push_back(paper_clustering);
    Series targets{ "targets (1 s, 8 s, 20 s)", {}, 0, 150, 0, false, vtkPlotPoints::CROSS };
    for (const auto& t : kTargets)
      targets.xy.push_back(t);
    series.push_back(targets);
    if (!unfinished.xy.empty())
      series.push_back(unfinished);
    for (const Series& s : series)
      for (const auto& [x, y] : s.xy)
        extend(x, y);
    // The N^1 guide through our total at the size nearest 100k (else the targets' 100k).
    double guide_n = 100000, guide_t = 1.0;
    if (total.count("default")) {
      double best = 1e300;
      for (const auto& [n, t] : total["default"].xy)
        if (std::abs(std::log(n / 1e5)) < best) {
          best = std::abs(std::log(n / 1e5));
          guide_n = n;
          guide_t = t;
        }
    }
    Series guide{ "N^1 guide", {}, 130, 130, 130, true, 0, 1.5f, true };
    for (double n : { x_lo, x_hi })
      guide.xy.emplace_back(n, guide_t * n / guide_n);
    series.insert(series.begin(), guide);
    for (const Series& s : series)
      addSeries(chart, s);

    x_axis->SetBehavior(vtkAxis::FIXED);
    y_axis->SetBehavior(vtkAxis::FIXED);
    x_axis->SetUnscaledRange(x_lo / 1.5, x_hi * 1.5);
    y_axis->SetUnscaledRange(y_lo / 2, y_hi * 2);
    // Ticks at 1, 2 and 5 times the powers of ten, labelled 10k, 2M, 0.5 s; a log axis takes
    // their positions as log10.
    const auto ticks = [](vtkAxis* axis, double lo, double hi, bool points) {
      vtkNew<vtkDoubleArray> positions;
      vtkNew<vtkStringArray> labels;
      for (double decade = std::pow(10.0, std::floor(std::log10(lo))); decade <= hi;
           decade *= 10)
        for (double m : { 1.0, 2.0, 5.0 }) {
          const double v = m * decade;
          if (v < lo || v > hi)
            continue;
          positions->InsertNextValue(std::log10(v));
          labels->InsertNextValue(!points    ? format("%g", v)
                                  : v >= 1e6 ? format("%gM", v / 1e6)
                                  : v >= 1e3 ? format("%gk", v / 1e3)
                                             : format("%g", v));
        }
      axis->SetCustomTickPositions(positions, labels);
    };
    ticks(x_axis, x_lo / 1.5, x_hi * 1.5, true);
    ticks(y_axis, y_lo / 2, y_hi * 2, false);

    view->GetRenderWindow()->Render();
    vtkNew<vtkWindowToImageFilter> image;
    image->SetInput(view->GetRenderWindow());
    image->ReadFrontBufferOff();
    image->Update();
    vtkNew<vtkPNGWriter> writer;
    writer->SetFileName(args.png.c_str());
    writer->SetInputConnection(image->GetOutputPort());
    writer->Write();
    if (writer->GetErrorCode() != 0)
      throw std::runtime_error("cannot write " + args.png);
    std::printf("wrote %s\n", args.png.c_str());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "[hps_bench_plot] %s\n", e.what());
    return 1;
  }
  return 0;
}
