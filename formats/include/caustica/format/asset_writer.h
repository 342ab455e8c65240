#pragma once
// Streaming writer for asset format v1. Everything goes to `<path>.partial`; finish() writes the
// table of contents and renames the file into place, so a killed writer never leaves a partial
// file under the final name. Payloads may be written in any order, each exactly once.
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include "caustica/format/asset.h"
#include "caustica/format/byte_io.h"

namespace caustica::format {

class AssetWriter {
 public:
  AssetWriter() = default;
  AssetWriter(const AssetWriter&) = delete;
  AssetWriter& operator=(const AssetWriter&) = delete;
  ~AssetWriter();  // removes the temporary file unless finish() succeeded

  [[nodiscard]] Status open(const std::string& path, const AssetHeader& header,
                            const std::vector<LightSample>& lights,
                            const std::vector<float>& shell_radii, const LightDomain& domain = {},
                            const SymmetryAxis& axis = {});
  // Float cells, encoded as the header says; or bytes already in the header's encoding (the
  // only way for sparse payloads, which are checked against brick_layout.h).
  [[nodiscard]] Status writeSample(std::uint32_t index, const Cell* cells, std::uint64_t count);
  [[nodiscard]] Status writeEncodedSample(std::uint32_t index, const std::uint8_t* bytes, std::uint64_t size);
  [[nodiscard]] Status finish();
  [[nodiscard]] std::uint64_t bytesWritten() const noexcept { return offset_; }

 private:
  Status writeSection(std::uint32_t tag, std::uint32_t index, const void* data, std::uint64_t size);
  Status writeRaw(const void* data, std::uint64_t size);
  void abandon();

  std::FILE* file_ = nullptr;
  std::string path_, temp_path_;
  std::uint64_t offset_ = 0;
  std::uint64_t cells_per_sample_ = 0;
  std::vector<TocEntry> toc_;
  std::vector<bool> written_;
  Encoding encoding_ = Encoding::Float32RgbOct16;
  AssetHeader header_;
  std::vector<std::uint8_t> encoded_;
};

}  // namespace caustica::format
