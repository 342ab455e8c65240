#pragma once
// Streaming writer for the asset format (v5). Everything goes to `<path>.partial`; finish() writes the
// table of contents and renames the file into place, so a killed writer never leaves a partial
// file under the final name. Payloads may be written in any order, each exactly once.
//
// Resumable writes: beside the partial file, `<path>.partial.journal` lists every section whose
// bytes have been handed to the OS (the TOC entries so far, appended after each section). A
// writer opened with WriteMode::Resume on the same header and light samples checks the partial
// file's metadata byte for byte and each journalled payload against its checksum, drops the
// tail after the last good one, and appends from there: a bake killed at any moment and resumed
// writes the same bytes as one never interrupted (as long as payloads go in the same order).
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include "caustica/format/asset.h"
#include "caustica/format/byte_io.h"

namespace caustica::format {

enum class WriteMode { Fresh, Resume };

// Everything an asset holds besides its payloads.
struct AssetMetadata {
  AssetHeader header;
  std::vector<LightSample> lights;
  std::vector<float> shell_radii;  // shells only
  LightDomain domain;              // Sphere: no DOMN section
  LightHierarchy hierarchy;        // adaptive: an LHIE section
  SymmetryAxis axis;               // axial symmetry only
  bool has_mesh = false;           // the caster's mesh report (MESH section)
  MeshRecord mesh;
  ShardRecord shard;               // present: a shard (SHRD section), `lights` its own samples
};

class AssetWriter {
 public:
  AssetWriter() = default;
  AssetWriter(const AssetWriter&) = delete;
  AssetWriter& operator=(const AssetWriter&) = delete;
  ~AssetWriter();  // removes the temporary file unless finish() succeeded

  [[nodiscard]] Status open(const std::string& path, const AssetMetadata& metadata, WriteMode mode = WriteMode::Fresh);
  // The same asset in memory (no file, no journal): finish() leaves its bytes for takeBytes(), which
  // the runtime opens (CausticAsset::openMemory / openBorrowed). What an adaptive bake compares
  // its candidates on.
  [[nodiscard]] Status openInMemory(const AssetMetadata& metadata);
  [[nodiscard]] Status open(const std::string& path, const AssetHeader& header, const std::vector<LightSample>& lights,
                            const std::vector<float>& shell_radii, const LightDomain& domain = {},
                            const SymmetryAxis& axis = {}, WriteMode mode = WriteMode::Fresh);
  // Payloads already in the partial file a resumed writer continues (false after a fresh open).
  [[nodiscard]] bool hasSample(std::uint32_t index) const noexcept { return index < written_.size() && written_[index]; }
  [[nodiscard]] std::uint32_t resumedSamples() const noexcept { return resumed_; }
  // Keep the partial file and its journal when the writer is destroyed unfinished (so that a
  // later WriteMode::Resume continues it); by default both are removed.
  void keepPartial(bool keep) noexcept { keep_partial_ = keep; }
  [[nodiscard]] const std::string& partialPath() const noexcept { return temp_path_; }
  // Float cells, encoded as the header says; or bytes already in the header's encoding (sparse
  // payloads are checked against brick_layout.h). Either way no NaN or Inf reaches the file.
  [[nodiscard]] Status writeSample(std::uint32_t index, const Cell* cells, std::uint64_t count);
  [[nodiscard]] Status writeEncodedSample(std::uint32_t index, const std::uint8_t* bytes, std::uint64_t size);
  [[nodiscard]] Status finish();
  [[nodiscard]] std::uint64_t bytesWritten() const noexcept { return offset_; }
  // An in-memory writer's finished asset (empty otherwise); the writer keeps none of it.
  [[nodiscard]] std::vector<std::uint8_t> takeBytes() noexcept { return std::move(memory_bytes_); }

 private:
  Status writeSection(std::uint32_t tag, std::uint32_t index, const void* data, std::uint64_t size);
  Status writeRaw(const void* data, std::uint64_t size);
  Status journal(const TocEntry& e);
  Status resumeFrom(const std::vector<std::uint8_t>& prefix, const std::vector<TocEntry>& prefix_toc);
  Status startFresh(const std::vector<std::uint8_t>& prefix, const std::vector<TocEntry>& prefix_toc);
  Status begin(const std::string& path, const AssetMetadata& metadata, WriteMode mode, bool in_memory);
  [[nodiscard]] bool isOpen() const noexcept { return file_ != nullptr || in_memory_; }
  void abandon();

  std::FILE* file_ = nullptr;
  std::FILE* journal_ = nullptr;
  bool in_memory_ = false;                  // openInMemory(): sections go to memory_bytes_
  std::vector<std::uint8_t> memory_bytes_;
  std::string path_, temp_path_, journal_path_;
  bool keep_partial_ = false;
  std::uint32_t resumed_ = 0;
  std::uint64_t offset_ = 0;
  std::uint64_t cells_per_sample_ = 0;
  std::vector<TocEntry> toc_;
  std::vector<bool> written_;
  Encoding encoding_ = Encoding::Float32RgbOct16;
  AssetHeader header_;
  std::vector<std::uint8_t> encoded_;
};

}  // namespace caustica::format
