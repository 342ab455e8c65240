#include "caustica/format/asset_writer.h"

#include <cmath>
#include <cstring>
#if defined(__unix__) || defined(__APPLE__)
#include <unistd.h>
#endif

#include "caustica/format/brick_layout.h"
#include "caustica/format/cell_encoding.h"
#include "caustica/format/crc32.h"

namespace caustica::format {
namespace {
Status ioError(const std::string& what) { return Status{ErrorCode::IoError, what}; }
}  // namespace

AssetWriter::~AssetWriter() { abandon(); }

void AssetWriter::abandon() {
  if (file_ != nullptr) {
    std::fclose(file_);
    file_ = nullptr;
    std::remove(temp_path_.c_str());
  }
}

Status AssetWriter::writeRaw(const void* data, std::uint64_t size) {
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
  return writeRaw(data, size);
}

Status AssetWriter::open(const std::string& path, const AssetHeader& header,
                         const std::vector<LightSample>& lights,
                         const std::vector<float>& shell_radii, const LightDomain& domain,
                         const SymmetryAxis& axis) {
  abandon();
  if (lights.empty()) return Status{ErrorCode::InvalidArgument, "an asset needs at least one light sample"};
  if ((header.volume_type == VolumeType::Shells) != !shell_radii.empty() ||
      (header.volume_type == VolumeType::Shells && shell_radii.size() != header.shell_count))
    return Status{ErrorCode::InvalidArgument, "shell radii do not match the header"};
  path_ = path;
  temp_path_ = path + ".partial";
  file_ = std::fopen(temp_path_.c_str(), "wb");
  if (file_ == nullptr) return ioError("cannot create '" + temp_path_ + "'");
  offset_ = 0;
  toc_.clear();
  cells_per_sample_ = cellsPerSample(header);
  encoding_ = header.encoding;
  header_ = header;
  written_.assign(lights.size(), false);

  std::vector<std::uint8_t> bytes;
  encodePreamble(0, 0, 0, bytes);  // patched by finish()
  if (Status s = writeRaw(bytes.data(), bytes.size()); !s.ok()) return s;
  bytes.clear();
  encodeHeader(header, bytes);
  if (Status s = writeSection(kTagHeader, 0, bytes.data(), bytes.size()); !s.ok()) return s;
  bytes.clear();
  for (const LightSample& l : lights) encodeLightSample(l, bytes);
  if (Status s = writeSection(kTagLights, 0, bytes.data(), bytes.size()); !s.ok()) return s;
  if (!shell_radii.empty()) {
    bytes.clear();
    for (float r : shell_radii) {
      std::uint32_t v;
      std::memcpy(&v, &r, 4);
      for (int i = 0; i < 4; ++i) bytes.push_back(std::uint8_t(v >> (8 * i)));
    }
    if (Status s = writeSection(kTagRadii, 0, bytes.data(), bytes.size()); !s.ok()) return s;
  }
  if (domain.type != DomainType::Sphere) {
    bytes.clear();
    auto put = [&](const void* v) {
      std::uint32_t u;
      std::memcpy(&u, v, 4);
      for (int i = 0; i < 4; ++i) bytes.push_back(std::uint8_t(u >> (8 * i)));
    };
    const std::uint32_t type = std::uint32_t(domain.type), count = std::uint32_t(domain.directions.size());
    put(&type);
    for (float f : domain.axis) put(&f);
    put(&domain.cos_angle);
    put(&count);
    for (const auto& d : domain.directions)
      for (float f : d) put(&f);
    if (Status s = writeSection(kTagDomain, 0, bytes.data(), bytes.size()); !s.ok()) return s;
  }
  if (header.symmetry == Symmetry::Axial) {
    float v[6] = {axis.axis[0], axis.axis[1], axis.axis[2], axis.reference[0], axis.reference[1], axis.reference[2]};
    if (Status s = writeSection(kTagAxis, 0, v, sizeof v); !s.ok()) return s;
  }
  return Status::success();
}

Status AssetWriter::writeSample(std::uint32_t index, const Cell* cells, std::uint64_t count) {
  if (file_ == nullptr) return Status{ErrorCode::InvalidArgument, "writer is not open"};
  if (header_.volume_type == VolumeType::Sparse)
    return Status{ErrorCode::InvalidArgument, "sparse payloads are written cooked (writeEncodedSample)"};
  if (index >= written_.size() || written_[index] || count != cells_per_sample_)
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
  if (file_ == nullptr) return Status{ErrorCode::InvalidArgument, "writer is not open"};
  if (index >= written_.size() || written_[index])
    return Status{ErrorCode::InvalidArgument, "bad payload index"};
  if (header_.volume_type == VolumeType::Sparse) {
    BrickPayload bricks;
    if (Status s = parseBrickPayload(bytes, size, header_, bricks); !s.ok())
      return Status{ErrorCode::InvalidArgument, "payload " + std::to_string(index) + ": " + s.message};
    for (std::uint64_t i = 0; i < std::uint64_t(bricks.brick_count) * kBrickCells; ++i)
      for (float v : decodeCell(encoding_, bricks.bricks, i).rgb)
        if (!std::isfinite(v))
          return Status{ErrorCode::InvalidArgument, "payload " + std::to_string(index) + " holds a non-finite value"};
  } else if (size != cells_per_sample_ * cellBytes(encoding_)) {
    return Status{ErrorCode::InvalidArgument, "bad payload size"};
  }
  written_[index] = true;
  return writeSection(kTagSample, index, bytes, size);
}

Status AssetWriter::finish() {
  if (file_ == nullptr) return Status{ErrorCode::InvalidArgument, "writer is not open"};
  for (std::size_t i = 0; i < written_.size(); ++i)
    if (!written_[i]) return Status{ErrorCode::InvalidArgument, "payload " + std::to_string(i) + " was not written"};
  // Table of contents at the end, then the preamble that points to it.
  std::vector<std::uint8_t> bytes;
  for (const TocEntry& e : toc_) encodeTocEntry(e, bytes);
  const std::uint64_t toc_offset = offset_;
  if (Status s = writeRaw(bytes.data(), bytes.size()); !s.ok()) return s;
  std::vector<std::uint8_t> preamble;
  encodePreamble(toc_offset, std::uint32_t(toc_.size()), crc32(bytes.data(), bytes.size()), preamble);
  if (std::fseek(file_, 0, SEEK_SET) != 0 || std::fwrite(preamble.data(), 1, preamble.size(), file_) != preamble.size() ||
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
  return Status::success();
}

}  // namespace caustica::format
