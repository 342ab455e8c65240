#pragma once
// Bake progress: a bar with photons/s (or rays/s) and ETA on a terminal, plain log lines otherwise.
#include <chrono>
#include <mutex>
#include <string>

#include "caustica/baker/baker.h"

namespace caustica::cli {

class ProgressBar : public BakeObserver {
 public:
  // unit: what the baker counts ("photons"; a wavefront bake's "rays").
  explicit ProgressBar(bool quiet, std::string unit = "photons");
  ~ProgressBar() override;
  bool progress(std::uint64_t photons_done, std::uint64_t photons_total, std::uint32_t samples_done,
                std::uint32_t samples_total) override;
  void finish();

 private:
  bool quiet_, tty_;
  std::string unit_;
  bool drawn_ = false;
  std::mutex mutex_;
  std::chrono::steady_clock::time_point start_, last_;
  std::uint32_t last_logged_sample_ = ~0u;
};

}  // namespace caustica::cli
