// patchlight render --frames: the frame list, the output name of each frame, and which frames
// are left to render.
//
// `--frames A-B[:STEP]` renders frames A, A+STEP, ... up to B (inclusive); `--frames A` one
// frame. Each run of '#' in the output name is the frame number, zero-padded to the run's
// length (`out.####.exr` → out.0007.exr; a number wider than the run is written in full).
// What a frame renders is ResolveFrame's (render/scene/camera_path.h). These functions are the
// pieces a driver that shares frames among processes (ranks, farm tasks) needs as well.
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace patchlight {

/// Most frames one --frames may name: a day of 60 fps animation is 5.2 million frames, but a
/// run of more than 100000 frames is a typo in a range (an extra digit) rather than a plan.
inline constexpr int kMaxFramesPerRun = 100000;

/// The frames of "A", "A-B" or "A-B:STEP" (decimal digits only; 0 <= A <= B <= kMaxFrame,
/// STEP >= 1), in increasing order. Empty, with *error set to one line naming --frames and
/// what was expected, on bad text.
std::vector<int> ParseFrameRange(const std::string& text, std::string* error);

/// `pattern` has a run of '#' (a place for the frame number).
bool HasFramePattern(std::string_view pattern);

/// `pattern` with each run of '#' replaced by `frame` zero-padded to the run's length.
std::string ExpandFramePattern(std::string_view pattern, int frame);

/// One frame to render and where it goes.
struct FrameJob {
  int frame = 0;
  std::string output;
};

/// Each frame with its output name. More than one frame and an output without a '#' run is an
/// error (they would all go to one file): false, with *error naming the output.
bool FrameJobs(const std::vector<int>& frames, const std::string& output,
               std::vector<FrameJob>* jobs, std::string* error);

/// The jobs whose output does not exist yet (--skip-existing). Outputs are written to a
/// temporary file and renamed into place, so an existing output is a complete one. Prints one
/// line per skipped frame on stderr unless `quiet`.
std::vector<FrameJob> MissingFrames(const std::vector<FrameJob>& jobs, bool quiet);

/// The last line of a multi-frame run: frames rendered, skipped, and the wall time.
void PrintFramesSummary(int rendered, int skipped, double seconds);

}  // namespace patchlight
