#include "dendrogram.h"

#include <pcl_hierarchical_seg/io/cloud_io.h>
#include <pcl_hierarchical_seg/io/file_error.h>
#include <pcl_hierarchical_seg/segmentation_result.h>

#include <vtkImageData.h>
#include <vtkPNGWriter.h>
#include <vtkSmartPointer.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <stdexcept>

namespace hps_dendrogram {

namespace {

constexpr std::uint32_t kMixed = 0xFFFFFFFFu;
constexpr double kShare = 0.9; ///< a node is in a segment when this share of it is

using Histogram = std::map<std::uint32_t, std::size_t>;

struct Layout
{
  const hps::ClusterTree& tree;
  const std::vector<std::uint32_t>& labels;
  hps::NodeId first_drawn; ///< inner nodes with this id or more are drawn as merges
  Dendrogram out;

  /// Lays out the subtree of `node`; returns its index in out.nodes and fills its histogram.
  int
  visit(hps::NodeId node, Histogram& histogram)
  {
    DrawnNode drawn;
    drawn.id = node;
    drawn.size = tree.size(node);
    drawn.y = tree.isLeaf(node) ? 0.0 : tree.relativeRms(node);
    if (tree.isLeaf(node) || node < first_drawn) { // a cluster below the drawn merges
      for (const hps::PointIndex p : tree.points(node))
        ++histogram[p < labels.size() ? labels[p] : kMixed];
      drawn.x = static_cast<double>(out.leaves++);
    } else {
      const std::array<hps::NodeId, 2> children = tree.children(node);
      Histogram right;
      drawn.left = visit(children[0], histogram);
      drawn.right = visit(children[1], right);
      for (const auto& [label, count] : right)
        histogram[label] += count;
      const DrawnNode& l = out.nodes[static_cast<std::size_t>(drawn.left)];
      const DrawnNode& r = out.nodes[static_cast<std::size_t>(drawn.right)];
      drawn.x = 0.5 * (l.x + r.x);
      drawn.y = std::max({ drawn.y, l.y, r.y });
      ++out.merges;
    }
    for (const auto& [label, count] : histogram)
      if (label != kMixed &&
          static_cast<double>(count) >= kShare * static_cast<double>(drawn.size))
        drawn.segment = label;
    out.nodes.push_back(drawn);
    return static_cast<int>(out.nodes.size()) - 1;
  }
};

pcl::RGB
colourOf(std::uint32_t segment)
{
  if (segment == kMixed)
    return pcl::RGB(120, 120, 120);
  return pcl::segmentColour(segment);
}

/// Pixel positions of the plot.
struct Frame
{
  double left = 78, right = 16, top = 34, bottom = 30;
  double width, height, log_floor, log_max;
  std::size_t leaves;

  Frame(const Dendrogram& d, const PictureOptions& o) :
    width(o.width), height(o.height), log_floor(std::log10(d.y_floor)),
    log_max(std::log10(d.y_max)), leaves(std::max<std::size_t>(d.leaves, 1))
  {}
  double
  x(double position) const
  {
    return left + (position + 0.5) / static_cast<double>(leaves) * (width - left - right);
  }
  double
  y(double value) const
  {
    const double t = (std::log10(std::max(value, std::pow(10.0, log_floor))) - log_floor) /
                     std::max(log_max - log_floor, 1e-12);
    return top + (1 - t) * (height - top - bottom);
  }
  double
  base() const
  {
    return height - bottom;
  }
};

// ---- PNG: axis-aligned lines and a 3x5 digit font into an RGB buffer ---------------------

struct Raster
{
  int width, height;
  std::vector<std::uint8_t> rgb;

  Raster(int w, int h) : width(w), height(h), rgb(static_cast<std::size_t>(w) * h * 3, 255)
  {}

  void
  fill(double x0, double y0, double x1, double y1, const pcl::RGB& c)
  {
    const int xa = std::max(0, static_cast<int>(std::floor(std::min(x0, x1))));
    const int xb = std::min(width - 1, static_cast<int>(std::floor(std::max(x0, x1))));
    const int ya = std::max(0, static_cast<int>(std::floor(std::min(y0, y1))));
    const int yb = std::min(height - 1, static_cast<int>(std::floor(std::max(y0, y1))));
    for (int y = ya; y <= yb; ++y)
      for (int x = xa; x <= xb; ++x) {
        std::uint8_t* p = &rgb[(static_cast<std::size_t>(y) * width + x) * 3];
        p[0] = c.r;
        p[1] = c.g;
        p[2] = c.b;
      }
  }
  /// A line of width 2 from (x0, y0) to (x1, y1), horizontal or vertical.
  void
  line(double x0, double y0, double x1, double y1, const pcl::RGB& c)
  {
    fill(x0 - 1, y0 - 1, x1, y1, c);
  }
  /// Text of digits, '.', '-', 'e' and '%' at 2 pixels a font pixel, right-aligned at x.
  void
  text(const std::string& s, double x, double y, const pcl::RGB& c)
  {
    static const std::map<char, std::array<const char*, 5>> font = {
      { '0', { "###", "#.#", "#.#", "#.#", "###" } },
      { '1', { ".#.", "##.", ".#.", ".#.", "###" } },
      { '2', { "###", "..#", "###", "#..", "###" } },
      { '3', { "###", "..#", ".##", "..#", "###" } },
      { '4', { "#.#", "#.#", "###", "..#", "..#" } },
      { '5', { "###", "#..", "###", "..#", "###" } },
      { '6', { "###", "#..", "###", "#.#", "###" } },
      { '7', { "###", "..#", "..#", "..#", "..#" } },
      { '8', { "###", "#.#", "###", "#.#", "###" } },
      { '9', { "###", "#.#", "###", "..#", "###" } },
      { '.', { "...", "...", "...", "...", ".#." } },
      { '-', { "...", "...", "###", "...", "..." } },
      { 'e', { "...", "###", "###", "#..", "###" } },
    };
    double cursor = x - 8.0 * static_cast<double>(s.size());
    for (const char ch : s) {
      const auto glyph = font.find(ch);
      if (glyph != font.end())
        for (int row = 0; row < 5; ++row)
          for (int col = 0; col < 3; ++col)
            if (glyph->second[row][col] == '#')
              fill(cursor + 2 * col, y - 5 + 2 * row, cursor + 2 * col + 1, y - 4 + 2 * row, c);
      cursor += 8;
    }
  }
};

/// The decades 10^k within the plot's range, as k.
std::vector<int>
decades(const Frame& f)
{
  std::vector<int> out;
  for (int k = static_cast<int>(std::ceil(f.log_floor - 1e-9));
       k <= static_cast<int>(std::floor(f.log_max + 1e-9)); ++k)
    out.push_back(k);
  return out;
}

void
writePng(const std::string& path, const Dendrogram& d, const PictureOptions& o)
{
  const Frame f(d, o);
  Raster image(o.width, o.height);
  const pcl::RGB axis = pcl::RGB(60, 60, 60), light = pcl::RGB(225, 225, 225);
  for (const int k : decades(f)) {
    const double y = f.y(std::pow(10.0, k));
    image.fill(f.left, y, o.width - f.right, y, light);
    image.line(f.left - 6, y, f.left, y, axis);
    image.text("1e" + std::to_string(k), f.left - 10, y, axis);
  }
  image.line(f.left, f.top, f.left, f.base(), axis);
  image.line(f.left, f.base(), o.width - f.right, f.base(), axis);
  for (const DrawnNode& n : d.nodes) {
    if (n.left < 0) { // a cluster: a stem from the base
      image.line(f.x(n.x), f.base(), f.x(n.x), f.y(n.y), colourOf(n.segment));
      continue;
    }
    const DrawnNode& l = d.nodes[static_cast<std::size_t>(n.left)];
    const DrawnNode& r = d.nodes[static_cast<std::size_t>(n.right)];
    image.line(f.x(l.x), f.y(l.y), f.x(l.x), f.y(n.y), colourOf(l.segment));
    image.line(f.x(r.x), f.y(r.y), f.x(r.x), f.y(n.y), colourOf(r.segment));
    image.line(f.x(l.x), f.y(n.y), f.x(r.x), f.y(n.y), colourOf(n.segment));
  }
  if (o.cut_rms > 0) {
    const double y = f.y(o.cut_rms);
    for (double x = f.left; x < o.width - f.right; x += 12)
      image.line(x, y, std::min(x + 6, o.width - f.right), y, pcl::RGB(220, 0, 0));
  }

  auto data = vtkSmartPointer<vtkImageData>::New();
  data->SetDimensions(o.width, o.height, 1);
  data->AllocateScalars(VTK_UNSIGNED_CHAR, 3);
  auto* pixels = static_cast<std::uint8_t*>(data->GetScalarPointer());
  const std::size_t row_bytes = static_cast<std::size_t>(o.width) * 3;
  for (int y = 0; y < o.height; ++y) // VTK's rows run bottom-up
    std::copy_n(&image.rgb[static_cast<std::size_t>(y) * row_bytes], row_bytes,
                pixels + static_cast<std::size_t>(o.height - 1 - y) * row_bytes);
  hps::writeFileAtomicallyOrThrow(path, [&](const std::string& temporary) {
    auto writer = vtkSmartPointer<vtkPNGWriter>::New();
    writer->SetFileName(temporary.c_str());
    writer->SetInputData(data);
    writer->Write();
    if (writer->GetErrorCode() != 0)
      throw std::runtime_error("VTK's PNG writer failed");
  });
}

// ---- SVG --------------------------------------------------------------------------------

std::string
hex(const pcl::RGB& c)
{
  char buffer[8];
  std::snprintf(buffer, sizeof buffer, "#%02x%02x%02x", c.r, c.g, c.b);
  return buffer;
}

std::string
escaped(const std::string& text)
{
  std::string out;
  for (const char c : text)
    switch (c) {
    case '<':
      out += "&lt;";
      break;
    case '>':
      out += "&gt;";
      break;
    case '&':
      out += "&amp;";
      break;
    case '"':
      out += "&quot;";
      break;
    default:
      out += c;
    }
  return out;
}

void
writeSvg(const std::string& path, const Dendrogram& d, const PictureOptions& o)
{
  const Frame f(d, o);
  hps::writeFileAtomicallyOrThrow(path, [&](const std::string& temporary) {
    std::FILE* out = std::fopen(temporary.c_str(), "w");
    if (out == nullptr)
      throw std::runtime_error("cannot open for writing");
    const auto line = [&](const char* cls, double x0, double y0, double x1, double y1,
                          const pcl::RGB& c) {
      std::fprintf(out,
                   "<line class=\"%s\" x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" "
                   "stroke=\"%s\"/>\n",
                   cls, x0, y0, x1, y1, hex(c).c_str());
    };
    std::fprintf(out,
                 "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
                 "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"%d\" height=\"%d\" "
                 "viewBox=\"0 0 %d %d\" font-family=\"sans-serif\" font-size=\"12\" "
                 "stroke-width=\"2\" data-merges=\"%zu\" data-clusters=\"%zu\">\n"
                 "<rect width=\"100%%\" height=\"100%%\" fill=\"white\"/>\n"
                 "<text x=\"%.0f\" y=\"20\" font-size=\"14\">%s</text>\n",
                 o.width, o.height, o.width, o.height, d.merges, d.leaves, f.left,
                 escaped(o.title).c_str());
    for (const int k : decades(f)) {
      const double y = f.y(std::pow(10.0, k));
      line("grid", f.left, y, o.width - f.right, y, pcl::RGB(225, 225, 225));
      std::fprintf(out, "<text x=\"%.0f\" y=\"%.1f\" text-anchor=\"end\">1e%d</text>\n",
                   f.left - 6, y + 4, k);
    }
    std::fprintf(out,
                 "<text transform=\"translate(14 %.0f) rotate(-90)\" text-anchor=\"middle\">"
                 "relative RMS (of the bounding-box diagonal)</text>\n",
                 0.5 * (f.top + f.base()));
    line("axis", f.left, f.top, f.left, f.base(), pcl::RGB(60, 60, 60));
    line("axis", f.left, f.base(), o.width - f.right, f.base(), pcl::RGB(60, 60, 60));
    if (o.cut_rms > 0)
      std::fprintf(out,
                   "<line class=\"cut\" x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" "
                   "stroke=\"#dc0000\" stroke-dasharray=\"6 6\"/>\n",
                   f.left, f.y(o.cut_rms), o.width - f.right, f.y(o.cut_rms));
    for (const DrawnNode& n : d.nodes) {
      if (n.left < 0) {
        line("cluster", f.x(n.x), f.base(), f.x(n.x), f.y(n.y), colourOf(n.segment));
      } else {
        const DrawnNode& l = d.nodes[static_cast<std::size_t>(n.left)];
        const DrawnNode& r = d.nodes[static_cast<std::size_t>(n.right)];
        std::fprintf(out, "<g class=\"merge\" data-node=\"%u\">\n", n.id);
        line("link", f.x(l.x), f.y(l.y), f.x(l.x), f.y(n.y), colourOf(l.segment));
        line("link", f.x(r.x), f.y(r.y), f.x(r.x), f.y(n.y), colourOf(r.segment));
        line("link", f.x(l.x), f.y(n.y), f.x(r.x), f.y(n.y), colourOf(n.segment));
        std::fprintf(out, "</g>\n");
      }
      std::fprintf(out,
                   "<circle class=\"node\" data-node=\"%u\" data-size=\"%zu\" "
                   "data-rms=\"%.4g\" cx=\"%.1f\" cy=\"%.1f\" r=\"2\" fill=\"%s\">"
                   "<title>node %u: %zu points, relative RMS %.3g%s</title></circle>\n",
                   n.id, n.size, n.y, f.x(n.x), f.y(n.y), hex(colourOf(n.segment)).c_str(),
                   n.id, n.size, n.y,
                   n.segment == kMixed ? ", several segments"
                                       : (", segment " + std::to_string(n.segment)).c_str());
    }
    std::fprintf(out, "</svg>\n");
    const bool failed = std::ferror(out) != 0;
    if (std::fclose(out) != 0 || failed)
      throw std::runtime_error("write error");
  });
}

} // namespace

Dendrogram
layoutDendrogram(const hps::ClusterTree& tree, const std::vector<std::uint32_t>& tree_labels,
                 std::size_t merges)
{
  if (tree.empty())
    return {};
  const std::size_t inner = tree.nodeCount() - tree.pointCount();
  const std::size_t drawn = std::min(merges, inner);
  Layout layout{ tree, tree_labels, static_cast<hps::NodeId>(tree.nodeCount() - drawn), {} };
  Histogram histogram;
  layout.visit(tree.root(), histogram);
  Dendrogram& d = layout.out;
  double smallest = 0, largest = 0;
  for (const DrawnNode& n : d.nodes) {
    if (n.y > 0 && (smallest == 0 || n.y < smallest))
      smallest = n.y;
    largest = std::max(largest, n.y);
  }
  d.y_floor = smallest > 0 ? std::max(smallest / 2, 1e-9) : 1e-6;
  d.y_max = std::max(largest * 1.5, d.y_floor * 10);
  for (DrawnNode& n : d.nodes)
    n.y = std::max(n.y, d.y_floor);
  return d;
}

void
writeDendrogram(const std::string& path, const Dendrogram& dendrogram,
                const PictureOptions& options)
{
  Dendrogram d = dendrogram;
  if (options.cut_rms > 0) { // the cut must be inside the plot
    d.y_floor = std::min(d.y_floor, options.cut_rms / 2);
    d.y_max = std::max(d.y_max, options.cut_rms * 2);
  }
  const std::string extension = hps::lowerCaseExtension(path);
  try {
    if (extension == ".svg")
      writeSvg(path, d, options);
    else if (extension == ".png")
      writePng(path, d, options);
    else
      throw std::runtime_error("the dendrogram must be .png or .svg");
  } catch (const hps::FileError&) {
    throw;
  } catch (const std::exception& e) {
    throw std::runtime_error(path + ": " + e.what());
  }
}

} // namespace hps_dendrogram
