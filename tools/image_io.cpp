#include "image_io.h"

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>
#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "caustica/baker/error.h"
#include "receiver_options.h"
#include "text_file.h"

namespace caustica::cli {
namespace {

std::string extensionOf(const std::string& path) {
  std::string e = std::filesystem::path(path).extension().string();
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return e;
}

float srgbEncode(float v) {
  v = std::clamp(v, 0.0f, 1.0f);
  return v <= 0.0031308f ? 12.92f * v : 1.055f * std::pow(v, 1.0f / 2.4f) - 0.055f;
}

// 99.9th percentile of the channel values: a caustic's peak is a few pixels; mapping the very
// maximum to white would leave the rest of the picture dark.
float toneScale(const std::vector<const Image*>& images) {
  std::vector<float> values;
  for (const Image* im : images)
    for (const glm::vec3& p : im->pixels) values.push_back(std::max({p.x, p.y, p.z}));
  if (values.empty()) return 1.0f;
  const std::size_t k = std::min(values.size() - 1, std::size_t(double(values.size()) * 0.999));
  std::nth_element(values.begin(), values.begin() + std::ptrdiff_t(k), values.end());
  return values[k] > 0.0f ? values[k] : 1.0f;
}

void writeBuffer(const std::string& path, const OIIO::ImageBuf& buf) {
  const std::string tmp = path + ".partial" + std::filesystem::path(path).extension().string();
  if (!buf.write(tmp)) {
    std::remove(tmp.c_str());
    throw Error("cannot write '" + path + "': " + buf.geterror());
  }
  moveIntoPlace(tmp, path);
}

// An 8-bit sRGB picture of linear values divided by `scale`, with a colour bar below it.
OIIO::ImageBuf previewBuffer(const Image& im, float scale, bool bar) {
  const int bar_h = bar ? std::max(8, im.height / 16) : 0;
  OIIO::ImageSpec spec(im.width, im.height + bar_h, 3, OIIO::TypeDesc::UINT8);
  OIIO::ImageBuf buf(spec);
  std::vector<unsigned char> px(std::size_t(spec.width) * spec.height * 3, 0);
  for (int j = 0; j < im.height; ++j)
    for (int i = 0; i < im.width; ++i) {
      const glm::vec3 v = im.pixels[std::size_t(j) * im.width + i] / scale;
      for (int c = 0; c < 3; ++c) px[3 * (std::size_t(j) * im.width + i) + c] = (unsigned char)std::lround(255.0f * srgbEncode(v[c]));
    }
  for (int j = im.height + 2; j < spec.height; ++j)
    for (int i = 0; i < im.width; ++i) {
      const float v = float(i) / float(std::max(1, im.width - 1));
      for (int c = 0; c < 3; ++c) px[3 * (std::size_t(j) * im.width + i) + c] = (unsigned char)std::lround(255.0f * srgbEncode(v));
    }
  buf.set_pixels(OIIO::ROI(0, spec.width, 0, spec.height, 0, 1, 0, 3), OIIO::TypeDesc::UINT8, px.data());
  return buf;
}

// Images are measured against each other: a NaN or Inf would make every metric meaningless.
void requireFinite(const std::string& path, const Image& im) {
  for (std::size_t p = 0; p < im.pixels.size(); ++p)
    if (!std::isfinite(im.pixels[p].x) || !std::isfinite(im.pixels[p].y) || !std::isfinite(im.pixels[p].z))
      throw Error("'" + path + "' holds a non-finite value at pixel (" + std::to_string(p % std::size_t(im.width)) + ", " +
                       std::to_string(p / std::size_t(im.width)) + ")");
}

}  // namespace

void writeImage(const std::string& path, const Image& image, const std::map<std::string, std::string>& attributes) {
  for (const glm::vec3& p : image.pixels)
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
      throw Error("refusing to write '" + path + "': the image holds a non-finite value");
  const std::string ext = extensionOf(path);
  if (ext == ".csv") {
    std::ostringstream out;
    out.precision(9);
    for (int j = 0; j < image.height; ++j) {
      for (int i = 0; i < image.width; ++i) {
        const glm::vec3& p = image.pixels[std::size_t(j) * image.width + i];
        out << (i ? "," : "") << p.x << "," << p.y << "," << p.z;
      }
      out << "\n";
    }
    writeTextFile(path, out.str());
  } else if (ext == ".exr") {
    OIIO::ImageSpec spec(image.width, image.height, 3, OIIO::TypeDesc::FLOAT);
    spec.channelnames = {"R", "G", "B"};
    for (const auto& [k, v] : attributes) spec.attribute("caustica:" + k, v);
    OIIO::ImageBuf buf(spec);
    buf.set_pixels(OIIO::ROI(0, image.width, 0, image.height, 0, 1, 0, 3), OIIO::TypeDesc::FLOAT,
                   image.pixels.data());
    writeBuffer(path, buf);
  } else if (ext == ".png") {
    const float scale = toneScale({&image});
    OIIO::ImageBuf buf = previewBuffer(image, scale, true);
    char range[128];
    std::snprintf(range, sizeof range, "linear E/E0: black 0, white %.6g (colour bar below)", scale);
    buf.specmod().attribute("ImageDescription", range);
    // Label the bar when a font is available (it is optional: the range is also in the metadata).
    if (!OIIO::ImageBufAlgo::render_text(buf, 4, image.height + 2 + std::max(8, image.height / 16) - 2, range,
                                         std::max(8, image.height / 40), "", {1.0f, 0.2f, 0.2f}))
      (void)buf.geterror();
    writeBuffer(path, buf);
  } else {
    throw Error("unknown image extension '" + ext + "' for '" + path + "' (use .exr, .png or .csv)");
  }
}

Image readImage(const std::string& path) {
  const std::string ext = extensionOf(path);
  Image im;
  if (ext == ".csv") {
    std::ifstream in(path);
    if (!in) throw Error("cannot open '" + path + "'");
    std::string line;
    while (std::getline(in, line)) {
      if (line.empty()) continue;
      std::vector<float> row;
      std::stringstream ss(line);
      std::string cell;
      while (std::getline(ss, cell, ',')) {
        float v = 0.0f;
        if (!parseNumber(cell, v)) throw Error("'" + path + "': not a number: '" + cell + "'");
        row.push_back(v);
      }
      if (row.size() % 3 != 0 || (im.width != 0 && int(row.size() / 3) != im.width))
        throw Error("'" + path + "': rows must hold the same multiple of 3 values");
      im.width = int(row.size() / 3);
      for (std::size_t k = 0; k < row.size(); k += 3) im.pixels.emplace_back(row[k], row[k + 1], row[k + 2]);
      ++im.height;
    }
    if (im.width == 0) throw Error("'" + path + "' is empty");
    requireFinite(path, im);
    return im;
  }
  if (ext != ".exr") throw Error("cannot compare '" + path + "': use .exr or .csv (PNG is a tone-mapped preview)");
  OIIO::ImageBuf buf(path);
  if (!buf.read(0, 0, true, OIIO::TypeDesc::FLOAT)) throw Error("cannot read '" + path + "': " + buf.geterror());
  const OIIO::ImageSpec& spec = buf.spec();
  if (spec.nchannels < 3) throw Error("'" + path + "' has fewer than 3 channels");
  im.width = spec.width;
  im.height = spec.height;
  im.pixels.resize(std::size_t(im.width) * im.height);
  std::vector<float> px(std::size_t(im.width) * im.height * spec.nchannels);
  buf.get_pixels(OIIO::ROI(0, im.width, 0, im.height, 0, 1, 0, spec.nchannels), OIIO::TypeDesc::FLOAT, px.data());
  for (std::size_t p = 0; p < im.pixels.size(); ++p)
    im.pixels[p] = glm::vec3(px[p * spec.nchannels], px[p * spec.nchannels + 1], px[p * spec.nchannels + 2]);
  requireFinite(path, im);
  return im;
}

void writePicture(const std::string& path, const Image& image) {
  if (extensionOf(path) == ".png") {
    writeBuffer(path, previewBuffer(image, 1.0f, false));
  } else {
    writeImage(path, image);
  }
}

void writeComparison(const std::string& path, const std::vector<Image>& scaled, const Image* signed_error) {
  std::vector<const Image*> all;
  for (const Image& im : scaled) all.push_back(&im);
  const float scale = toneScale(all);
  const int w = scaled.front().width, h = scaled.front().height, gap = 4;
  const int panels = int(scaled.size()) + (signed_error ? 1 : 0);
  Image sheet;
  sheet.width = panels * w + (panels - 1) * gap;
  sheet.height = h;
  sheet.pixels.assign(std::size_t(sheet.width) * h, glm::vec3(scale * 0.25f));
  auto blit = [&](const Image& im, int panel, auto&& colour) {
    for (int j = 0; j < h; ++j)
      for (int i = 0; i < w; ++i)
        sheet.pixels[std::size_t(j) * sheet.width + panel * (w + gap) + i] = colour(im.pixels[std::size_t(j) * w + i]);
  };
  for (std::size_t k = 0; k < scaled.size(); ++k) blit(scaled[k], int(k), [](const glm::vec3& v) { return v; });
  if (signed_error) {
    float m = 0.0f;
    for (const glm::vec3& e : signed_error->pixels) m = std::max(m, std::fabs((e.x + e.y + e.z) / 3.0f));
    m = m > 0 ? m : 1.0f;
    blit(*signed_error, int(scaled.size()), [&](const glm::vec3& e) {
      const float v = std::clamp((e.x + e.y + e.z) / (3.0f * m), -1.0f, 1.0f);  // red: A above B
      const glm::vec3 c = v >= 0 ? glm::vec3(1.0f, 1.0f - v, 1.0f - v) : glm::vec3(1.0f + v, 1.0f + v, 1.0f);
      return c * scale;
    });
  }
  OIIO::ImageBuf buf = previewBuffer(sheet, scale, false);
  writeBuffer(path, buf);
}

}  // namespace caustica::cli
