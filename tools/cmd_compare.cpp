// caustica compare A B [--block N] [--row J] [-o diff.png]: error metrics of A against the reference B, one
// JSON line; with --block N both images are first averaged over N x N pixel blocks (the error of
// a caustic's structure rather than of its sharpest pixels).
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "caustica/baker/error.h"
#include "commands.h"
#include "image_io.h"
#include "image_metrics.h"

namespace caustica::cli {

Run addCompare(CLI::App& app) {
  struct Options {
    std::string a, b, output;
    std::vector<std::string> panels;
    int block = 1;
    int row = -1;
  };
  auto o = std::make_shared<Options>();
  app.add_option("a", o->a, "image to measure (.exr or .csv)")->required();
  app.add_option("b", o->b, "reference image (.exr or .csv)")->required();
  app.add_option("-o,--output", o->output, "side-by-side picture A | B | signed error (.png)");
  app.add_option("--panel", o->panels, "another image shown between A and B in the picture (repeatable; not measured)");
  app.add_option("--block", o->block, "average both images over N x N pixel blocks first (N divides the size)")
      ->check(CLI::Range(1, 4096));
  app.add_option("--row", o->row, "measure row J alone (from the top; an in-scattering closed form holds one row)")
      ->check(CLI::NonNegativeNumber);
  return [o]() {
    Image A = readImage(o->a), B = readImage(o->b);
    if (A.width != B.width || A.height != B.height)
      throw Error("images differ in size: " + std::to_string(A.width) + "x" + std::to_string(A.height) + " and " +
                       std::to_string(B.width) + "x" + std::to_string(B.height));
    // The same reduction for A, B and every panel: one row (--row), then N x N blocks (--block).
    auto reduce = [&](Image in) {
      if (o->row >= 0) {
        if (o->row >= in.height) throw Error("--row " + std::to_string(o->row) + " is outside the images' " + std::to_string(in.height) + " rows");
        Image out;
        out.width = in.width, out.height = 1;
        out.pixels.assign(in.pixels.begin() + std::ptrdiff_t(o->row) * in.width, in.pixels.begin() + std::ptrdiff_t(o->row + 1) * in.width);
        in = std::move(out);
      }
      return blockMeans(in, o->block);
    };
    A = reduce(std::move(A)), B = reduce(std::move(B));
    Image err = A;
    const nlohmann::ordered_json j = toJson(measureImage(A.pixels, B.pixels, &err.pixels));
    std::printf("%s\n", j.dump().c_str());
    if (!o->output.empty()) {
      std::vector<Image> shown{A};
      for (const std::string& p : o->panels) {
        const Image P = reduce(readImage(p));  // as A and B were
        if (P.width != A.width || P.height != A.height) throw Error("--panel '" + p + "' differs in size from '" + o->a + "'");
        shown.push_back(P);
      }
      shown.push_back(B);
      writeComparison(o->output, shown, &err);
    }
    return 0;
  };
}

}  // namespace caustica::cli
