// caustica export ASSET -o OUT.vdb [--slices DIR] [--res N] [--tolerance T]
// One OpenVDB grid per light sample, named caustic_<index> (RGB g = E_spec/E0, a fog volume),
// and direction_<index> (the mean propagation direction), each with the light direction, the
// geodesic index and the caster's frame as metadata, so that Houdini and Blender open them.
// Shell assets are resampled onto voxels (--res per axis); vdb assets give their finest voxels,
// coarser bricks interpolated onto them, and only the slots that hold bricks are visited. --slices writes the three central
// EXR slices of every sample for a quick look. OpenVDB is included by this file alone.
#include <openvdb/openvdb.h>

#include <cmath>
#include <filesystem>

#include <glm/geometric.hpp>

#include "caustica/internal/asset_view.h"
#include "caustica/baker/error.h"
#include "caustica/brick_volume.h"
#include "caustica/octahedral.h"
#include "caustica/runtime.h"
#include "commands.h"
#include "image_io.h"
#include "text_file.h"

namespace caustica::cli {
namespace {

struct VoxelLayout {
  int n;
  float h;
  glm::vec3 lo;
};

}  // namespace

Run addExport(CLI::App& app) {
  struct Options {
    std::string asset, output, slices;
    int res = 0;
    float tolerance = 0.0f;
  };
  auto o = std::make_shared<Options>();
  app.add_option("asset", o->asset, "asset file (.caustic)")->required();
  app.add_option("-o,--output", o->output, "OpenVDB file (.vdb)")->required();
  app.add_option("--slices", o->slices, "folder for EXR slices (xy, xz, yz through the centre) of every sample");
  app.add_option("--res", o->res, "voxels per axis for shell assets (default: 2 x shells)")->check(CLI::Range(2, 2048));
  app.add_option("--tolerance", o->tolerance, "leave out voxels whose largest channel is at most this")->check(CLI::NonNegativeNumber);
  return [o]() {
    CausticAsset asset;
    if (Status s = asset.openFile(o->asset); !s.ok()) throw Error(s.message);
    const format::AssetView& v = assetView(asset);
    const format::AssetHeader& h = v.header();
    // A wavefront holds rays, not a field: its value at a point depends on the receiver's normal,
    // and sampling it into voxels would be both slow and the blur the rays avoid.
    if (!storesField(asset))
      throw Error("'" + o->asset + "' is a wavefront asset (rays, not voxels) and has no OpenVDB form; render it with "
                  "'caustica render', or bake a grid or vdb volume to export");
    const glm::vec3 O(h.centre[0], h.centre[1], h.centre[2]);
    VoxelLayout L;
    L.n = fieldResolution(asset) > 0 ? fieldResolution(asset) : (o->res ? o->res : int(2 * h.shell_count));
    L.h = 2.0f * h.volume_radius / float(L.n);
    L.lo = O - glm::vec3(h.volume_radius);

    openvdb::initialize();
    // Index (i, j, k) -> world lo + (i + 1/2) h: voxel centres on the cell centres.
    openvdb::math::Transform::Ptr xform = openvdb::math::Transform::createLinearTransform(L.h);
    xform->postTranslate(openvdb::Vec3d(L.lo.x + 0.5 * L.h, L.lo.y + 0.5 * L.h, L.lo.z + 0.5 * L.h));
    openvdb::GridPtrVec grids;
    for (std::size_t s = 0; s < v.sampleCount(); ++s) {
      auto g = openvdb::Vec3SGrid::create(openvdb::Vec3s(0.0f));
      auto d = openvdb::Vec3SGrid::create(openvdb::Vec3s(0.0f));
      auto ga = g->getAccessor();
      auto da = d->getAccessor();
      for (int k = 0; k < L.n; ++k)
        for (int j = 0; j < L.n; ++j)
          for (int i = 0; i < L.n; ++i) {
            glm::vec3 rgb, dir;
            fieldVoxel(asset, std::uint32_t(s), L.n, i, j, k, rgb, dir);
            if (!(std::max({rgb.x, rgb.y, rgb.z}) > o->tolerance)) continue;
            ga.setValue(openvdb::Coord(i, j, k), openvdb::Vec3s(rgb.x, rgb.y, rgb.z));
            da.setValue(openvdb::Coord(i, j, k), openvdb::Vec3s(dir.x, dir.y, dir.z));
          }
      const auto& light = v.lights()[s];
      for (openvdb::Vec3SGrid::Ptr grid : {g, d}) {
        grid->setTransform(xform->copy());
        grid->insertMeta("light_direction", openvdb::Vec3SMetadata(openvdb::Vec3s(light.direction[0], light.direction[1], light.direction[2])));
        grid->insertMeta("geodesic_index", openvdb::Int32Metadata(std::int32_t(light.geodesic_index)));
        grid->insertMeta("sample_index", openvdb::Int32Metadata(std::int32_t(s)));
        grid->insertMeta("caster_centre", openvdb::Vec3SMetadata(openvdb::Vec3s(O.x, O.y, O.z)));
        grid->insertMeta("caster_radius", openvdb::FloatMetadata(h.bounding_radius));
        grid->pruneGrid();
      }
      g->setName("caustic_" + std::to_string(s));
      g->setGridClass(openvdb::GRID_FOG_VOLUME);
      g->insertMeta("quantity", openvdb::StringMetadata("E_spec/E0 on a surface facing the caster centre, RGB"));
      d->setName("direction_" + std::to_string(s));
      d->setVectorType(openvdb::VEC_INVARIANT);
      grids.push_back(g);
      grids.push_back(d);

      if (!o->slices.empty()) {
        std::filesystem::create_directories(o->slices);
        const int mid = L.n / 2;
        const char* names[3] = {"xy", "xz", "yz"};
        for (int plane = 0; plane < 3; ++plane) {
          Image img;
          img.width = img.height = L.n;
          img.pixels.resize(std::size_t(L.n) * L.n);
          for (int r = 0; r < L.n; ++r)
            for (int c = 0; c < L.n; ++c) {
              const int row = L.n - 1 - r;  // image rows from the top: the second axis decreasing
              glm::vec3 rgb, dir;
              if (plane == 0) fieldVoxel(asset, std::uint32_t(s), L.n, c, r, mid, rgb, dir);
              if (plane == 1) fieldVoxel(asset, std::uint32_t(s), L.n, c, mid, r, rgb, dir);
              if (plane == 2) fieldVoxel(asset, std::uint32_t(s), L.n, mid, c, r, rgb, dir);
              img.pixels[std::size_t(row) * L.n + c] = rgb;
            }
          writeImage((std::filesystem::path(o->slices) / ("sample_" + std::to_string(s) + "_" + names[plane] + ".exr")).string(),
                     img, {{"source", o->asset}, {"sample", std::to_string(s)}, {"slice", names[plane]}});
        }
      }
    }
    // Written beside the target and renamed into place.
    const std::string tmp = o->output + ".partial.vdb";
    try {
      openvdb::io::File file(tmp);
      openvdb::MetaMap meta;
      meta.insertMeta("creator", openvdb::StringMetadata("caustica export"));
      meta.insertMeta("source", openvdb::StringMetadata(o->asset));
      file.write(grids, meta);
      file.close();
    } catch (const openvdb::Exception& e) {
      std::filesystem::remove(tmp);
      throw Error(std::string("cannot write '") + o->output + "': " + e.what());
    }
    moveIntoPlace(tmp, o->output);
    return 0;
  };
}

}  // namespace caustica::cli
