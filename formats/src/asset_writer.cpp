#include "caustica/format/asset_writer.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#if defined(__unix__) || defined(__APPLE__)
#include <unistd.h>
#endif

#include "caustica/format/brick_layout.h"
#include "caustica/format/cell_encoding.h"
#include "caustica/format/crc32.h"
#include "caustica/format/file_io.h"
#include "caustica/format/wavefront_layout.h"
#include "payloads/payload_codec.h"

namespace caustica::format {
namespace {
Status ioError(const std::string& what) { return Status{ErrorCode::IoError, what}; }
}  // namespace

AssetWriter::~AssetWriter() { abandon(); }

void AssetWriter::abandon() {
  in_memory_ = false;
  if (journal_ != nullptr) std::fclose(journal_), journal_ = nullptr;
  if (file_ != nullptr) {
    std::fclose(file_);
    file_ = nullptr;
    if (!keep_partial_) {
      std::remove(temp_path_.c_str());
      std::remove(journal_path_.c_str());
    }
  }
}

// The journal: 16 bytes of preamble, then one TOC entry (32 bytes, byte_io.h) per section whose
// bytes were flushed to the partial file before the entry was written.
namespace {
constexpr char kJournalMagic[8] = {'C', 'A', 'U', 'S', 'J', 'R', 'N', 'L'};
constexpr std::size_t kJournalPreambleBytes = 16;
}  // namespace

Status AssetWriter::journal(const TocEntry& e) {
  if (in_memory_) return Status::success();  // nothing to resume
  std::vector<std::uint8_t> bytes;
  encodeTocEntry(e, bytes);
  if (std::fflush(file_) != 0 || std::fwrite(bytes.data(), 1, bytes.size(), journal_) != bytes.size() ||
      std::fflush(journal_) != 0)
    return ioError("cannot write '" + journal_path_ + "'");
  return Status::success();
}

Status AssetWriter::writeRaw(const void* data, std::uint64_t size) {
  if (in_memory_) {
    const auto* b = static_cast<const std::uint8_t*>(data);
    if (size > 0) memory_bytes_.insert(memory_bytes_.end(), b, b + size);
    offset_ += size;
    return Status::success();
  }
  if (size > 0 && std::fwrite(data, 1, size, file_) != size)
    return ioError("cannot write '" + temp_path_ + "'");
  offset_ += size;
  return Status::success();
}

Status AssetWriter::writeSection(std::uint32_t tag, std::uint32_t index, const void* data,
                                 std::uint64_t size) {
  // Sections start on 16-byte boundaries so that payloads can be used in place.
  static const std::uint8_t zeros[16] = {};
  if (Status s = writeRaw(zeros, (16 - offset_ % 16) % 16); !s.ok()) return s;
  toc_.push_back(TocEntry{tag, index, offset_, size, crc32(data, size)});
  if (Status s = writeRaw(data, size); !s.ok()) return s;
  return journal(toc_.back());
}

Status AssetWriter::open(const std::string& path, const AssetHeader& header, const std::vector<LightSample>& lights,
                         const std::vector<float>& shell_radii, const LightDomain& domain, const SymmetryAxis& axis,
                         WriteMode mode) {
  AssetMetadata m;
  m.header = header;
  m.lights = lights;
  m.shell_radii = shell_radii;
  m.domain = domain;
  m.axis = axis;
  return open(path, m, mode);
}

Status AssetWriter::open(const std::string& path, const AssetMetadata& meta, WriteMode mode) {
  return begin(path, meta, mode, false);
}

Status AssetWriter::openInMemory(const AssetMetadata& meta) { return begin(std::string(), meta, WriteMode::Fresh, true); }

Status AssetWriter::begin(const std::string& path, const AssetMetadata& meta, WriteMode mode, bool in_memory) {
  abandon();
  const AssetHeader& header = meta.header;
  const detail::PayloadCodec* codec = detail::payloadCodec(header.volume_type);
  if (codec == nullptr) return Status{ErrorCode::InvalidArgument, "unknown volume type " + std::to_string(unsigned(header.volume_type))};
  if (header.channels != 0 && (header.channels != kChannelFluence || !codec->carriesFluence()))
    return Status{ErrorCode::InvalidArgument, "channels: only the fluence channel, and not for wavefront assets"};
  if (meta.lights.empty()) return Status{ErrorCode::InvalidArgument, "an asset needs at least one light sample"};
  if (codec->storesShellRadii() != !meta.shell_radii.empty() || (codec->storesShellRadii() && meta.shell_radii.size() != header.shell_count))
    return Status{ErrorCode::InvalidArgument, "shell radii do not match the header"};
  path_ = path;
  temp_path_ = path + ".partial";
  journal_path_ = temp_path_ + ".journal";
  toc_.clear();
  resumed_ = 0;
  cells_per_sample_ = cellsPerSample(header);
  encoding_ = header.encoding;
  header_ = header;
  written_.assign(meta.lights.size(), false);

  // 1. Everything before the payloads, in memory: the preamble (patched by finish()) and the
  //    metadata sections, each on a 16-byte boundary.
  std::vector<std::uint8_t> prefix, bytes;
  std::vector<TocEntry> prefix_toc;
  encodePreamble(0, 0, 0, prefix);
  auto section = [&](std::uint32_t tag, const std::vector<std::uint8_t>& data) {
    prefix.resize((prefix.size() + 15) / 16 * 16, 0);
    prefix_toc.push_back(TocEntry{tag, 0, prefix.size(), data.size(), crc32(data.data(), data.size())});
    prefix.insert(prefix.end(), data.begin(), data.end());
  };
  encodeHeader(header, bytes);
  section(kTagHeader, bytes);
  bytes.clear();
  for (const LightSample& l : meta.lights) encodeLightSample(l, bytes);
  section(kTagLights, bytes);
  if (!meta.shell_radii.empty()) {
    bytes.clear();
    for (float r : meta.shell_radii) putF32(bytes, r);
    section(kTagRadii, bytes);
  }
  const LightDomain& domain = meta.domain;
  if (domain.type != DomainType::Sphere) {
    bytes.clear();
    putU32(bytes, std::uint32_t(domain.type));
    for (float f : domain.axis) putF32(bytes, f);
    putF32(bytes, domain.cos_angle);
    putU32(bytes, std::uint32_t(domain.directions.size()));
    for (const auto& d : domain.directions)
      for (float f : d) putF32(bytes, f);
    section(kTagDomain, bytes);
  }
  if (header.symmetry == Symmetry::Axial) {
    bytes.clear();
    for (float f : meta.axis.axis) putF32(bytes, f);
    for (float f : meta.axis.reference) putF32(bytes, f);
    section(kTagAxis, bytes);
  }
  if (meta.hierarchy.adaptive) {
    bytes.clear();
    putU32(bytes, meta.hierarchy.base_level);
    putU32(bytes, 0);
    section(kTagHierarchy, bytes);
  }
  if (meta.has_mesh) {
    bytes.clear();
    encodeMeshRecord(meta.mesh, bytes);
    section(kTagMesh, bytes);
  }
  if (meta.shard.present) {
    const ShardRecord& r = meta.shard;
    if (r.indices.size() != meta.lights.size() || r.count == 0 || r.index >= r.count || r.total < meta.lights.size())
      return Status{ErrorCode::InvalidArgument, "shard record does not match its light samples"};
    for (std::size_t k = 0; k < r.indices.size(); ++k)
      if (r.indices[k] >= r.total || (k > 0 && r.indices[k] <= r.indices[k - 1]))
        return Status{ErrorCode::InvalidArgument, "shard record: sample indices must increase and lie below the total"};
    bytes.clear();
    putU32(bytes, r.index);
    putU32(bytes, r.count);
    putU32(bytes, r.total);
    putU32(bytes, 0);
    for (std::uint32_t i : r.indices) putU32(bytes, i);
    section(kTagShard, bytes);
  }

  // 2. In memory: the prefix, and the payloads to come.
  if (in_memory) {
    in_memory_ = true;
    memory_bytes_.clear();
    offset_ = 0;
    if (Status s = writeRaw(prefix.data(), prefix.size()); !s.ok()) return s;
    toc_ = prefix_toc;
    return Status::success();
  }

  // 3. Resume: continue a partial file of the same metadata, if there is one.
  if (mode == WriteMode::Resume) {
    std::FILE* probe = std::fopen(temp_path_.c_str(), "rb");
    if (probe != nullptr) {
      std::fclose(probe);
      return resumeFrom(prefix, prefix_toc);
    }
  }

  // 4. Fresh.
  return startFresh(prefix, prefix_toc);
}

// A new partial file holding the prefix, and a journal naming its sections.
Status AssetWriter::startFresh(const std::vector<std::uint8_t>& prefix, const std::vector<TocEntry>& prefix_toc) {
  file_ = std::fopen(temp_path_.c_str(), "wb");
  if (file_ == nullptr) return ioError("cannot create '" + temp_path_ + "'");
  journal_ = std::fopen(journal_path_.c_str(), "wb");
  if (journal_ == nullptr) return ioError("cannot create '" + journal_path_ + "'");
  offset_ = 0;
  toc_.clear();
  if (Status s = writeRaw(prefix.data(), prefix.size()); !s.ok()) return s;
  std::uint8_t jp[kJournalPreambleBytes] = {};
  std::memcpy(jp, kJournalMagic, 8);
  if (std::fwrite(jp, 1, sizeof jp, journal_) != sizeof jp) return ioError("cannot write '" + journal_path_ + "'");
  for (const TocEntry& e : prefix_toc) {
    toc_.push_back(e);
    if (Status s = journal(e); !s.ok()) return s;
  }
  return Status::success();
}

Status AssetWriter::resumeFrom(const std::vector<std::uint8_t>& prefix, const std::vector<TocEntry>& prefix_toc) {
  const Status different{ErrorCode::InvalidArgument,
                         "'" + temp_path_ + "' was started by a different bake (header or light samples differ); "
                         "remove it or bake without --resume"};
  // 1. The partial file starts with exactly this bake's metadata.
  file_ = std::fopen(temp_path_.c_str(), "r+b");
  if (file_ == nullptr) return ioError("cannot open '" + temp_path_ + "'");
  std::vector<std::uint8_t> have(prefix.size());
  if (std::fread(have.data(), 1, have.size(), file_) != have.size()) {
    // Killed before even the metadata was written: nothing to keep, start afresh.
    std::fclose(file_);
    file_ = nullptr;
    return startFresh(prefix, prefix_toc);
  }
  // The preamble is a placeholder until finish() patches it (a writer killed inside finish()
  // leaves it patched): compare what follows it.
  if (!std::equal(have.begin() + kPreambleBytes, have.end(), prefix.begin() + kPreambleBytes)) return different;
  std::uint64_t file_size = 0;
  if (!seekToEnd(file_) || !tellOffset(file_, file_size)) return ioError("cannot read '" + temp_path_ + "'");

  // 2. The journal: its metadata entries equal ours; then the payloads, each accepted while it
  //    follows the last one, lies in the file and matches its checksum.
  std::vector<TocEntry> entries;
  if (std::FILE* j = std::fopen(journal_path_.c_str(), "rb")) {
    std::uint8_t jp[kJournalPreambleBytes];
    std::uint8_t rec[kTocEntryBytes];
    if (std::fread(jp, 1, sizeof jp, j) == sizeof jp && std::memcmp(jp, kJournalMagic, 8) == 0)
      while (std::fread(rec, 1, sizeof rec, j) == sizeof rec) entries.push_back(decodeTocEntry(rec));
    std::fclose(j);
  }
  if (entries.size() < prefix_toc.size()) entries.clear();
  for (std::size_t i = 0; i < prefix_toc.size() && !entries.empty(); ++i) {
    const TocEntry &a = entries[i], &b = prefix_toc[i];
    if (a.tag != b.tag || a.index != b.index || a.offset != b.offset || a.size != b.size || a.crc != b.crc) return different;
  }
  toc_ = prefix_toc;
  std::uint64_t end = prefix.size();
  std::vector<std::uint8_t> buf;
  for (std::size_t i = prefix_toc.size(); i < entries.size(); ++i) {
    const TocEntry& e = entries[i];
    if (e.tag != kTagSample || e.index >= written_.size() || written_[e.index] || e.offset != (end + 15) / 16 * 16 ||
        e.size > file_size || e.offset > file_size - e.size)
      break;
    buf.resize(std::size_t(e.size));
    if (!seekTo(file_, e.offset) || std::fread(buf.data(), 1, buf.size(), file_) != buf.size() ||
        crc32(buf.data(), buf.size()) != e.crc)
      break;
    toc_.push_back(e);
    written_[e.index] = true;
    ++resumed_;
    end = e.offset + e.size;
  }

  // 3. Cut what follows the last good payload, rewrite the journal to match, append from there.
  std::fclose(file_);
  file_ = nullptr;
  if (!truncateFile(temp_path_, end)) return ioError("cannot truncate '" + temp_path_ + "' (resuming needs a POSIX system)");
  file_ = std::fopen(temp_path_.c_str(), "r+b");
  if (file_ == nullptr || !seekToEnd(file_)) return ioError("cannot open '" + temp_path_ + "'");
  offset_ = end;
  const std::string tmp = journal_path_ + ".tmp";
  journal_ = std::fopen(tmp.c_str(), "wb");
  if (journal_ == nullptr) return ioError("cannot create '" + tmp + "'");
  std::uint8_t jp[kJournalPreambleBytes] = {};
  std::memcpy(jp, kJournalMagic, 8);
  if (std::fwrite(jp, 1, sizeof jp, journal_) != sizeof jp) return ioError("cannot write '" + tmp + "'");
  for (const TocEntry& e : toc_)
    if (Status s = journal(e); !s.ok()) return s;
  if (std::rename(tmp.c_str(), journal_path_.c_str()) != 0) return ioError("cannot rename '" + tmp + "'");
  return Status::success();
}

Status AssetWriter::writeSample(std::uint32_t index, const Cell* cells, std::uint64_t count) {
  if (!isOpen()) return Status{ErrorCode::InvalidArgument, "writer is not open"};
  if (!detail::payloadCodec(header_.volume_type)->writesCells())
    return Status{ErrorCode::InvalidArgument, "sparse and wavefront payloads are written encoded (writeEncodedSample)"};
  if (index >= written_.size() || written_[index] || count != cells_per_sample_ * cellSets(header_))
    return Status{ErrorCode::InvalidArgument, "bad payload index or size"};
  // No NaN or Inf may reach an asset.
  for (std::uint64_t i = 0; i < count; ++i)
    for (float v : cells[i].rgb)
      if (!std::isfinite(v))
        return Status{ErrorCode::InvalidArgument, "payload " + std::to_string(index) + " holds a non-finite value"};
  written_[index] = true;
  if (encoding_ == Encoding::Float32RgbOct16) return writeSection(kTagSample, index, cells, count * sizeof(Cell));
  encodeCells(encoding_, cells, count, encoded_);
  return writeSection(kTagSample, index, encoded_.data(), encoded_.size());
}

Status AssetWriter::writeEncodedSample(std::uint32_t index, const std::uint8_t* bytes, std::uint64_t size) {
  if (!isOpen()) return Status{ErrorCode::InvalidArgument, "writer is not open"};
  if (index >= written_.size() || written_[index])
    return Status{ErrorCode::InvalidArgument, "bad payload index"};
  if (Status s = detail::payloadCodec(header_.volume_type)->checkEncoded(bytes, size, header_); !s.ok())
    return Status{ErrorCode::InvalidArgument, "payload " + std::to_string(index) + ": " + s.message};
  written_[index] = true;
  return writeSection(kTagSample, index, bytes, size);
}

Status AssetWriter::finish() {
  if (!isOpen()) return Status{ErrorCode::InvalidArgument, "writer is not open"};
  for (std::size_t i = 0; i < written_.size(); ++i)
    if (!written_[i]) return Status{ErrorCode::InvalidArgument, "payload " + std::to_string(i) + " was not written"};
  // Table of contents at the end, then the preamble that points to it.
  std::vector<std::uint8_t> bytes;
  for (const TocEntry& e : toc_) encodeTocEntry(e, bytes);
  const std::uint64_t toc_offset = offset_;
  if (Status s = writeRaw(bytes.data(), bytes.size()); !s.ok()) return s;
  std::vector<std::uint8_t> preamble;
  encodePreamble(toc_offset, std::uint32_t(toc_.size()), crc32(bytes.data(), bytes.size()), preamble);
  if (in_memory_) {
    std::copy(preamble.begin(), preamble.end(), memory_bytes_.begin());
    in_memory_ = false;
    return Status::success();
  }
  if (!seekTo(file_, 0) || std::fwrite(preamble.data(), 1, preamble.size(), file_) != preamble.size() ||
      std::fflush(file_) != 0)
    return ioError("cannot write '" + temp_path_ + "'");
#if defined(__unix__) || defined(__APPLE__)
  if (::fsync(fileno(file_)) != 0) return ioError("cannot sync '" + temp_path_ + "'");
#endif
  std::fclose(file_);
  file_ = nullptr;
  if (std::rename(temp_path_.c_str(), path_.c_str()) != 0) {
    std::remove(temp_path_.c_str());
    return ioError("cannot rename '" + temp_path_ + "' to '" + path_ + "'");
  }
  if (journal_ != nullptr) std::fclose(journal_), journal_ = nullptr;
  std::remove(journal_path_.c_str());
  return Status::success();
}

}  // namespace caustica::format
