// The frame list and output names of render --frames (samples/cli_frames.h).
#include "samples/cli_frames.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace patchlight {
namespace {

TEST(CliFrames, ParsesRangesAndSteps) {
  std::string error;
  EXPECT_EQ(ParseFrameRange("7", &error), (std::vector<int>{7}));
  EXPECT_EQ(ParseFrameRange("0-3", &error), (std::vector<int>{0, 1, 2, 3}));
  EXPECT_EQ(ParseFrameRange("3-3", &error), (std::vector<int>{3}));
  EXPECT_EQ(ParseFrameRange("1-10:4", &error), (std::vector<int>{1, 5, 9}));
  EXPECT_EQ(ParseFrameRange("0-8:4", &error), (std::vector<int>{0, 4, 8}));
  EXPECT_EQ(ParseFrameRange("5-6:100", &error), (std::vector<int>{5}));
  // The last frames representable, without stepping past kMaxFrame (overflow).
  EXPECT_EQ(ParseFrameRange("999999990-999999999:7", &error),
            (std::vector<int>{999999990, 999999997}));
}

TEST(CliFrames, RefusesBadText) {
  for (const char* text : {"",      "-",     "a",      "1-",       "-3",
                           "3-1",   "1-5:0", "1-5:",   "1:2",      "1-2-3",
                           "+1",    " 1",    "1 ",     "1,2",      "1000000000",
                           "0-1e3", "0x10",  "1-5:-1", "0-200000", "99999999999999999999"}) {
    std::string error;
    EXPECT_TRUE(ParseFrameRange(text, &error).empty()) << "'" << text << "'";
    EXPECT_TRUE(error.starts_with("--frames: expected ")) << error;
    EXPECT_NE(error.find(std::string("got '") + text + "'"), std::string::npos) << error;
  }
  std::string error;
  ParseFrameRange("9-2", &error);
  EXPECT_EQ(error, "--frames: expected A <= B in A-B, got '9-2'");
  ParseFrameRange("0-100000", &error);
  EXPECT_EQ(error, "--frames: expected at most 100000 frames, got '0-100000'");
  EXPECT_EQ(ParseFrameRange("0-99999", &error).size(), 100000u);
}

TEST(CliFrames, ExpandsEachRunOfHashes) {
  EXPECT_EQ(ExpandFramePattern("out.####.exr", 7), "out.0007.exr");
  EXPECT_EQ(ExpandFramePattern("out.#.exr", 7), "out.7.exr");
  EXPECT_EQ(ExpandFramePattern("out.##.exr", 1234), "out.1234.exr");  // wider: in full
  EXPECT_EQ(ExpandFramePattern("f###/img_##.png", 5), "f005/img_05.png");
  EXPECT_EQ(ExpandFramePattern("plain.png", 5), "plain.png");
  EXPECT_TRUE(HasFramePattern("a#b"));
  EXPECT_FALSE(HasFramePattern("ab.png"));
}

TEST(CliFrames, SeveralFramesNeedAPattern) {
  std::vector<FrameJob> jobs;
  std::string error;
  ASSERT_TRUE(FrameJobs({3}, "still.png", &jobs, &error));
  ASSERT_EQ(jobs.size(), 1u);
  EXPECT_EQ(jobs[0].output, "still.png");
  EXPECT_FALSE(FrameJobs({3, 4}, "still.png", &jobs, &error));
  EXPECT_EQ(error,
            "still.png: 2 frames need a run of '#' in the output name for the frame number (e.g. "
            "-o out.####.exr)");
  ASSERT_TRUE(FrameJobs({3, 4}, "t.###.png", &jobs, &error));
  EXPECT_EQ(jobs[1].frame, 4);
  EXPECT_EQ(jobs[1].output, "t.004.png");
}

}  // namespace
}  // namespace patchlight
