// patchlight — samples: a progress bar on stderr for long renders.
//
// Shown only when stderr is a terminal and the caller did not ask for quiet, and only once the
// work has taken longer than a second (short renders print nothing extra). Update() may be
// called from several threads at once; a call that finds another one drawing skips its turn.
#pragma once

#include <chrono>
#include <mutex>
#include <string>

namespace patchlight {

class ProgressBar {
 public:
  /// `label` prefixes the bar ("rendering"); `enabled` false makes every call a no-op.
  ProgressBar(std::string label, bool enabled);
  ~ProgressBar();
  ProgressBar(const ProgressBar&) = delete;
  ProgressBar& operator=(const ProgressBar&) = delete;

  /// `done` of `total` units finished. Redraws at most every 0.1 s, after the first second.
  void Update(int done, int total);
  /// Erases the bar (if it was drawn), so the next message starts on a clean line.
  void Finish();

  /// True when stderr is a terminal (where a bar that redraws itself makes sense).
  static bool StderrIsTerminal();

 private:
  using Clock = std::chrono::steady_clock;
  std::string label_;
  bool enabled_;
  bool drawn_ = false;
  Clock::time_point start_;
  Clock::time_point lastDraw_;
  std::mutex mutex_;
};

}  // namespace patchlight
