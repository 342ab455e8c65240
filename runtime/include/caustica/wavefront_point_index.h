#pragma once
// Point lookups of a wavefront frame at a game's rate: the frame's samples' beams decoded and moved
// by their derivatives once, when the light changes, under a tree whose bounds are fitted to the
// moved rays (the asset's own tree must grow its bounds for any move a lookup might make, and on a
// caster like the bunny then culls nothing). lookup(p, n) is CausticAsset::lookup(frame, p, n):
// the same beams and the same flux, summed in another order (equal to ~1e-6 relative).
//
// prepare() every frame is cheap when nothing changed: a sample whose light angle is the same keeps
// its tree (a new pose alone rebuilds nothing). lookup() is const and may run on any number of
// threads at once; prepare() must not run beside them.
#include <cstddef>
#include <cstdint>
#include <vector>

#include <glm/vec3.hpp>

#include "caustica/runtime.h"
#include "caustica/wavefront_lookup.h"

namespace caustica {

class WavefrontPointIndex {
 public:
  // The index of `frame` (of `asset`, which must outlive the lookups). False when the asset holds
  // no beams, the frame is not valid for it, a sample fails its checksum, or memory runs out
  // (then lookup() returns zero).
  [[nodiscard]] bool prepare(const CausticAsset& asset, const CausticFrame& frame) noexcept;
  // prepare() in steps for the engine's job system: begin() says how many steps there are, one
  // for each sheet of each sample that needs a tree (-1: the frame cannot be indexed; at most
  // kMaxSteps), buildStep(i) builds one (i < that; any thread, each once), finish() makes the
  // index live (false when a step failed or was not run). A step a sheet, not a sample: the three
  // samples of a frame would keep one of two threads idle half the time.
  static constexpr int kMaxSteps = CausticFrame::kMaxSamples * int(format::kMaxSheets);
  [[nodiscard]] int begin(const CausticAsset& asset, const CausticFrame& frame) noexcept;
  [[nodiscard]] bool buildStep(int i) noexcept;
  [[nodiscard]] bool finish() noexcept;
  // E/E0 at world point p on a receiver with world normal n: CausticAsset::lookup(frame, p, n).
  [[nodiscard]] glm::vec3 lookup(const glm::vec3& p, const glm::vec3& n) const noexcept;
  // The samples rebuilt by the last prepare() (0 when nothing changed), the beams held and the bytes.
  [[nodiscard]] int rebuilt() const noexcept { return rebuilt_; }
  [[nodiscard]] std::size_t beamCount() const noexcept;
  [[nodiscard]] std::size_t bytes() const noexcept;

  // A bound of half-lines x + t w (t >= 0): within `radius` of the cone at `apex` around `axis`
  // of half-angle theta (cos_theta <= 0: it bounds nothing).
  // And a box holding the lines' part within the reach (lo > hi on an axis: nothing there).
  struct Bound {
    glm::vec3 apex{0.0f}, axis{0.0f, 0.0f, 1.0f};
    float radius = 0.0f, cos_theta = 0.0f, sin_theta = 1.0f;
    glm::vec3 lo{0.0f}, hi{0.0f};
  };
  struct Node {
    Bound bound;
    std::uint32_t first = 0, count = 0;  // a leaf's beams, or an inner node's children (in `children`)
    bool leaf = false;
  };

 private:
  // One sheet's beams under their quadtree (root -1: no beams).
  struct Sheet {
    std::vector<WaveBeam> beams;  // in the sample's frame, moved: what wavefrontValue() tests
    std::vector<Node> nodes;
    std::vector<std::uint32_t> children;
    int root = -1;
    bool built = false;
  };
  struct Tree {
    std::uint32_t sample = 0;
    float angle[2] = {0.0f, 0.0f};
    bool built = false;  // every sheet
    Sheet sheets[format::kMaxSheets];
  };
  [[nodiscard]] static bool build(Sheet& sheet, std::uint32_t s, const glm::vec2& angle, const format::WavefrontPayload& w, float spacing,
                                  float reach) noexcept;
  [[nodiscard]] static glm::vec3 treeValue(const Tree& tree, const glm::vec3& rel, const glm::vec3& n) noexcept;

  Tree trees_[CausticFrame::kMaxSamples];
  int tree_of_[CausticFrame::kMaxSamples] = {0, 1, 2};  // frame slot k -> its tree
  CausticFrame frame_;
  const CausticAsset* asset_ = nullptr;          // live: lookups read it
  const CausticAsset* pending_asset_ = nullptr;  // between begin() and finish()
  int step_tree_[kMaxSteps] = {};   // buildStep(i)'s tree
  int step_sheet_[kMaxSteps] = {};  // and its sheet
  int steps_ = 0, trees_built_ = 0;
  float reach_ = 0.0f;
  int rebuilt_ = 0;
};

}  // namespace caustica
