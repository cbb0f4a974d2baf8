// The progress bar: "\r" redraws one line; "\r\x1b[K" (erase to end of line) removes it.
#include "samples/progress_bar.h"

#include <unistd.h>

#include <cstdio>
#include <utility>

namespace patchlight {
namespace {

constexpr double kDelaySeconds = 1.0;   // nothing for renders shorter than this
constexpr double kRedrawSeconds = 0.1;  // at most ten redraws a second
constexpr int kBarWidth = 30;           // characters between the brackets

double Between(std::chrono::steady_clock::time_point a, std::chrono::steady_clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

}  // namespace

ProgressBar::ProgressBar(std::string label, bool enabled)
    : label_(std::move(label)), enabled_(enabled), start_(Clock::now()), lastDraw_(start_) {}

ProgressBar::~ProgressBar() {
  Finish();
}

bool ProgressBar::StderrIsTerminal() {
  return isatty(STDERR_FILENO) == 1;
}

void ProgressBar::Update(int done, int total) {
  if (!enabled_ || total <= 0) return;
  std::unique_lock<std::mutex> lock(mutex_, std::try_to_lock);
  if (!lock.owns_lock()) return;  // another thread is drawing: this update adds nothing
  const Clock::time_point now = Clock::now();
  const double elapsed = Between(start_, now);
  if (elapsed < kDelaySeconds) return;
  if (drawn_ && Between(lastDraw_, now) < kRedrawSeconds && done < total) return;
  const double fraction = done >= total ? 1.0 : double(done) / total;
  const int filled = int(fraction * kBarWidth);
  char bar[kBarWidth + 1];
  for (int i = 0; i < kBarWidth; ++i) bar[i] = i < filled ? '#' : '.';
  bar[kBarWidth] = '\0';
  std::fprintf(stderr, "\rpatchlight: %s [%s] %3d%%  %.1f s", label_.c_str(), bar,
               int(fraction * 100.0), elapsed);
  std::fflush(stderr);
  drawn_ = true;
  lastDraw_ = now;
}

void ProgressBar::Finish() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!drawn_) return;
  std::fputs("\r\x1b[K", stderr);
  std::fflush(stderr);
  drawn_ = false;
}

}  // namespace patchlight
