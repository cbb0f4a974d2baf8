// The frame list of --frames, output names per frame, and the frames left to render.
#include "samples/cli_frames.h"

#include "render/scene/camera_path.h"  // kMaxFrame

#include <charconv>
#include <cstdio>
#include <filesystem>
#include <system_error>

namespace patchlight {
namespace {

// A decimal frame number in [0, kMaxFrame], digits only (no sign, no space).
bool ParseFrameNumber(std::string_view text, int* out) {
  if (text.empty() || text.size() > 9) return false;  // kMaxFrame has nine digits
  for (char c : text)
    if (c < '0' || c > '9') return false;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), *out);
  return ec == std::errc() && end == text.data() + text.size() && *out <= kMaxFrame;
}

}  // namespace

std::vector<int> ParseFrameRange(const std::string& text, std::string* error) {
  auto fail = [&](const std::string& what) {
    if (error) *error = "--frames: expected " + what + ", got '" + text + "'";
    return std::vector<int>{};
  };
  const std::string syntax = "A, A-B or A-B:STEP (frame numbers in [0, " +
                             std::to_string(kMaxFrame) + "], A <= B, STEP >= 1)";
  const std::string_view s(text);
  const size_t dash = s.find('-'), colon = s.find(':');
  if (colon != std::string_view::npos && (dash == std::string_view::npos || colon < dash))
    return fail(syntax);  // a step needs a range
  int first = 0, last = 0, step = 1;
  if (!ParseFrameNumber(s.substr(0, dash), &first)) return fail(syntax);
  last = first;
  if (dash != std::string_view::npos) {
    const std::string_view end = s.substr(
        dash + 1, colon == std::string_view::npos ? std::string_view::npos : colon - dash - 1);
    if (!ParseFrameNumber(end, &last)) return fail(syntax);
    if (colon != std::string_view::npos &&
        (!ParseFrameNumber(s.substr(colon + 1), &step) || step < 1))
      return fail(syntax);
  }
  if (first > last) return fail("A <= B in A-B");
  if ((last - first) / step >= kMaxFramesPerRun)
    return fail("at most " + std::to_string(kMaxFramesPerRun) + " frames");
  std::vector<int> frames;
  for (int f = first; f <= last; f += step) {
    frames.push_back(f);
    if (last - f < step) break;  // f + step would pass last (and might overflow)
  }
  return frames;
}

bool HasFramePattern(std::string_view pattern) {
  return pattern.find('#') != std::string_view::npos;
}

std::string ExpandFramePattern(std::string_view pattern, int frame) {
  const std::string digits = std::to_string(frame);
  std::string out;
  for (size_t i = 0; i < pattern.size();) {
    if (pattern[i] != '#') {
      out += pattern[i++];
      continue;
    }
    size_t run = 0;
    while (i + run < pattern.size() && pattern[i + run] == '#') ++run;
    if (digits.size() < run) out.append(run - digits.size(), '0');
    out += digits;
    i += run;
  }
  return out;
}

bool FrameJobs(const std::vector<int>& frames, const std::string& output,
               std::vector<FrameJob>* jobs, std::string* error) {
  if (frames.size() > 1 && !HasFramePattern(output)) {
    if (error)
      *error = output + ": " + std::to_string(frames.size()) +
               " frames need a run of '#' in the output name for the frame number (e.g. "
               "-o out.####.exr)";
    return false;
  }
  jobs->clear();
  for (int f : frames) jobs->push_back({f, ExpandFramePattern(output, f)});
  return true;
}

std::vector<FrameJob> MissingFrames(const std::vector<FrameJob>& jobs, bool quiet) {
  std::vector<FrameJob> missing;
  for (const FrameJob& job : jobs) {
    std::error_code ec;
    if (!std::filesystem::exists(job.output, ec)) {
      missing.push_back(job);
    } else if (!quiet) {
      std::fprintf(stderr, "patchlight: frame %d: %s exists, skipped\n", job.frame,
                   job.output.c_str());
    }
  }
  return missing;
}

void PrintFramesSummary(int rendered, int skipped, double seconds) {
  std::fprintf(stderr, "patchlight: %d frames rendered, %d skipped (existing) in %.2f s\n",
               rendered, skipped, seconds);
}

}  // namespace patchlight
