#include "text_file.h"

#include <filesystem>
#include <fstream>
#include <iterator>

#include "caustica/baker/error.h"

namespace caustica::cli {

void moveIntoPlace(const std::string& tmp, const std::string& path) {
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::remove(tmp.c_str());
    throw Error("cannot rename to '" + path + "': " + ec.message(), Error::Kind::Io);
  }
}

void writeTextFile(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".partial";
  {
    std::ofstream out(tmp, std::ios::binary);
    out << text;
    if (!out.flush()) {
      std::remove(tmp.c_str());
      throw Error("cannot write '" + path + "'", Error::Kind::Io);
    }
  }
  moveIntoPlace(tmp, path);
}

std::string readTextFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error("cannot read '" + path + "'", Error::Kind::Io);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

}  // namespace caustica::cli
