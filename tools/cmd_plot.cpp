// caustica plot CSV -x COLUMN -y COLUMN --series COLUMN [--series COLUMN ...] -o OUT.png
// A log-log plot of a benchmark's CSV: one polyline per distinct value of the series columns,
// points sorted by x, decade grid lines, axis labels and a legend.
#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "caustica/baker/error.h"
#include "commands.h"
#include "text_file.h"

namespace caustica::cli {
namespace {

std::vector<std::string> splitCsv(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  std::string cell;
  while (std::getline(ss, cell, ',')) out.push_back(cell);
  return out;
}

const char* kFont = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";

// Text whose baseline lies inside the picture (OpenImageIO asserts on text it cannot place).
void text(OIIO::ImageBuf& img, int x, int y, const std::string& s, int size, const float* colour) {
  if (s.empty() || y - size < 0 || y >= img.spec().height || x < 0 || x >= img.spec().width) return;
  if (!OIIO::ImageBufAlgo::render_text(img, x, y, s, size, std::filesystem::exists(kFont) ? kFont : "",
                                       OIIO::cspan<float>(colour, 3)))
    (void)img.geterror();  // no font: the plot stays readable by its legend colours
}

}  // namespace

Run addPlot(CLI::App& app) {
  struct Options {
    std::string csv, x, y, output, title;
    std::vector<std::string> series;
  };
  auto o = std::make_shared<Options>();
  app.add_option("csv", o->csv, "CSV with a header line")->required();
  app.add_option("-x", o->x, "column for the x axis (log)")->required();
  app.add_option("-y", o->y, "column for the y axis (log)")->required();
  app.add_option("--series", o->series, "columns whose values name a curve")->required();
  app.add_option("--title", o->title, "title");
  app.add_option("-o,--output", o->output, "picture (.png)")->required();
  return [o]() {
    std::ifstream in(o->csv);
    if (!in) throw Error("cannot open '" + o->csv + "'");
    std::string line;
    std::getline(in, line);
    const std::vector<std::string> head = splitCsv(line);
    auto column = [&](const std::string& name) {
      const auto it = std::find(head.begin(), head.end(), name);
      if (it == head.end()) throw Error("'" + o->csv + "' has no column '" + name + "'");
      return std::size_t(it - head.begin());
    };
    const std::size_t cx = column(o->x), cy = column(o->y);
    std::vector<std::size_t> cs;
    for (const std::string& s : o->series) cs.push_back(column(s));
    std::map<std::string, std::vector<std::pair<double, double>>> curves;
    while (std::getline(in, line)) {
      const std::vector<std::string> f = splitCsv(line);
      if (f.size() < head.size()) continue;
      const double x = std::atof(f[cx].c_str()), y = std::atof(f[cy].c_str());
      if (!(x > 0) || !(y > 0) || !std::isfinite(x) || !std::isfinite(y)) continue;  // a log axis shows neither
      std::string key;
      for (std::size_t c : cs) key += (key.empty() ? "" : " ") + f[c];
      curves[key].emplace_back(x, y);
    }
    if (curves.empty()) throw Error("'" + o->csv + "' has no positive points to plot");
    double x0 = INFINITY, x1 = 0, y0 = INFINITY, y1 = 0;
    for (auto& [k, pts] : curves) {
      std::sort(pts.begin(), pts.end());
      for (auto [x, y] : pts) x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
    }
    const double lx0 = std::floor(std::log10(x0)), lx1 = std::max(lx0 + 1, std::ceil(std::log10(x1)));
    const double ly0 = std::floor(std::log10(y0)), ly1 = std::max(ly0 + 1, std::ceil(std::log10(y1)));
    // The legend has a row per curve: the picture grows to hold them all.
    const int W = 900, L = 90, R = 260, T = 50, B = 70;
    const int H = std::max(600, T + 40 + 22 * int(curves.size()));
    OIIO::ImageBuf img(OIIO::ImageSpec(W, H, 3, OIIO::TypeDesc::UINT8));
    const float white[3] = {1, 1, 1}, grey[3] = {0.85f, 0.85f, 0.85f}, black[3] = {0, 0, 0};
    OIIO::ImageBufAlgo::fill(img, white);
    auto X = [&](double x) { return L + int((std::log10(x) - lx0) / (lx1 - lx0) * (W - L - R)); };
    auto Y = [&](double y) { return H - B - int((std::log10(y) - ly0) / (ly1 - ly0) * (H - T - B)); };
    for (double e = lx0; e <= lx1; ++e) {
      OIIO::ImageBufAlgo::render_line(img, X(std::pow(10, e)), T, X(std::pow(10, e)), H - B, grey);
      text(img, X(std::pow(10, e)) - 14, H - B + 22, "1e" + std::to_string(int(e)), 14, black);
    }
    for (double e = ly0; e <= ly1; ++e) {
      OIIO::ImageBufAlgo::render_line(img, L, Y(std::pow(10, e)), W - R, Y(std::pow(10, e)), grey);
      text(img, L - 50, Y(std::pow(10, e)) + 5, "1e" + std::to_string(int(e)), 14, black);
    }
    OIIO::ImageBufAlgo::render_box(img, L, T, W - R, H - B, black);
    text(img, (W - R) / 2 - 40, H - 20, o->x, 16, black);
    text(img, 10, T - 15, o->y, 16, black);
    text(img, L, 30, o->title, 18, black);
    int row = 0;
    for (auto& [name, pts] : curves) {
      const float hue = float(row) / float(curves.size());
      const float c[3] = {0.5f + 0.5f * std::cos(6.2832f * hue), 0.5f + 0.5f * std::cos(6.2832f * (hue - 0.333f)),
                          0.5f + 0.5f * std::cos(6.2832f * (hue - 0.667f))};
      const float col[3] = {0.85f * c[0], 0.85f * c[1], 0.85f * c[2]};
      for (std::size_t k = 0; k < pts.size(); ++k) {
        const int px = X(pts[k].first), py = Y(pts[k].second);
        OIIO::ImageBufAlgo::render_box(img, px - 3, py - 3, px + 3, py + 3, col, true);
        if (k > 0) OIIO::ImageBufAlgo::render_line(img, X(pts[k - 1].first), Y(pts[k - 1].second), px, py, col);
      }
      OIIO::ImageBufAlgo::render_box(img, W - R + 15, T + 10 + 22 * row, W - R + 30, T + 25 + 22 * row, col, true);
      text(img, W - R + 38, T + 24 + 22 * row, name, 14, black);
      ++row;
    }
    const std::string tmp = o->output + ".partial.png";
    if (!img.write(tmp)) {
      std::remove(tmp.c_str());
      throw Error("cannot write '" + o->output + "': " + img.geterror());
    }
    moveIntoPlace(tmp, o->output);
    return 0;
  };
}

}  // namespace caustica::cli
