#pragma once
// `caustica merge`: the shards of one bake (`caustica bake --shard I/N`, baker.h ShardSpec) joined
// into its asset, byte-identical to the bake done at once: every shard carries the whole bake's
// metadata, and each sample's payload depends on its index alone (docs/DESIGN.md "Sharded bakes").
#include <cstdint>
#include <string>
#include <vector>

namespace caustica {

struct MergeSummary {
  std::uint32_t shards = 0, samples = 0;
  std::uint64_t bytes = 0;
};

// Checks that `parts` are shards of one bake (the same scene hash and metadata, the same N) that
// cover every light sample exactly once, each holding exactly its own samples, with intact
// payloads; then writes the asset at `output` atomically. Throws Error with a one-line message
// naming the shard at fault (missing, duplicate, foreign, corrupt); nothing is written then.
MergeSummary mergeShards(const std::vector<std::string>& parts, const std::string& output);

}  // namespace caustica
