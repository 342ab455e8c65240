// caustica merge PART... -o ASSET: the shards of one bake (bake --shard I/N) joined into its asset,
// byte-identical to the bake done at once (caustica/baker/shard_merge.h).
#include <cstdio>

#include "caustica/baker/shard_merge.h"
#include "asset_library.h"
#include "commands.h"

namespace caustica::cli {

Run addMerge(CLI::App& app) {
  struct Options {
    std::vector<std::string> parts;
    std::string output, stamp;
  };
  auto o = std::make_shared<Options>();
  app.add_option("parts", o->parts, "the shard files of one bake (bake --shard I/N), in any order")->required();
  app.add_option("-o,--output", o->output, "asset to write (.caustic)")->required();
  app.add_option("--stamp", o->stamp, "then record the asset as up to date for these inputs (bake-all's emitted jobs)");
  return [o]() {
    const MergeSummary s = mergeShards(o->parts, o->output);
    if (!o->stamp.empty()) writeStamp(o->output, o->stamp);
    std::printf("merged %u shards, %u light samples: wrote %s (%.2f MB)\n", s.shards, s.samples, o->output.c_str(), double(s.bytes) * 1e-6);
    return 0;
  };
}

}  // namespace caustica::cli
