#include "progress_bar.h"

#include <unistd.h>

#include <cstdio>
#include <string>
#include <utility>

#include <spdlog/spdlog.h>

namespace caustica::cli {
namespace {
std::string duration(double s) {
  char buf[32];
  if (s < 60) std::snprintf(buf, sizeof buf, "%.0fs", s);
  else if (s < 3600) std::snprintf(buf, sizeof buf, "%dm%02ds", int(s) / 60, int(s) % 60);
  else std::snprintf(buf, sizeof buf, "%dh%02dm", int(s) / 3600, (int(s) / 60) % 60);
  return buf;
}
}  // namespace

ProgressBar::ProgressBar(bool quiet, std::string unit)
    : quiet_(quiet), tty_(isatty(STDERR_FILENO) != 0), unit_(std::move(unit)), start_(std::chrono::steady_clock::now()), last_(start_) {}

ProgressBar::~ProgressBar() { finish(); }

void ProgressBar::finish() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (drawn_) std::fputc('\n', stderr);
  drawn_ = false;
}

bool ProgressBar::progress(std::uint64_t done, std::uint64_t total, std::uint32_t samples_done,
                           std::uint32_t samples_total) {
  if (quiet_) return true;
  std::unique_lock<std::mutex> lock(mutex_, std::try_to_lock);
  if (!lock.owns_lock()) return true;
  const auto now = std::chrono::steady_clock::now();
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  const double rate = elapsed > 0 ? double(done) / elapsed : 0.0;
  const double eta = rate > 0 ? double(total - done) / rate : 0.0;
  if (tty_) {
    if (now - last_ < std::chrono::milliseconds(200) && done < total) return true;
    last_ = now;
    const int width = 30;
    const int filled = int(double(width) * double(done) / double(total));
    std::string bar(std::size_t(filled), '=');
    bar.resize(width, ' ');
    std::fprintf(stderr, "\r[%s] %5.1f%%  sample %u/%u  %.2f M %s/s  ETA %s   ", bar.c_str(),
                 100.0 * double(done) / double(total), samples_done + 1, samples_total, rate * 1e-6, unit_.c_str(),
                 duration(eta).c_str());
    std::fflush(stderr);
    drawn_ = true;
  } else if (samples_done != last_logged_sample_ &&
             (samples_total <= 20 || samples_done % ((samples_total + 9) / 10) == 0)) {
    last_logged_sample_ = samples_done;
    spdlog::info("sample {}/{}, {:.2f} M {}/s, ETA {}", samples_done + 1, samples_total, rate * 1e-6, unit_,
                 duration(eta));
  }
  return true;
}

}  // namespace caustica::cli
