// patchlight merge -o OUT IN...: region images (render --region) assembled into their frame.
//
// The inputs are read back into the pixels the renders wrote (ReadRenderedImage: EXR floats as
// they are; PNG and TIFF codes decoded, checked to encode back to the same codes), assembled
// (AssembleRegions: copies, never blends), and written with the first input's description and
// render attributes: a frame covered by regions of one render gives the file a single render
// of it gives. Everything is checked before anything is written, and the output is written
// atomically, so a refusal leaves no file.
#include "samples/cli.h"

#include "render/image_region.h"
#include "render/io/image_encode.h"  // detail::AttributeText: attributes compared as text
#include "render/io/image_io.h"

#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <system_error>
#include <vector>

namespace patchlight {
namespace {

struct MergeArgs {
  std::string output;
  std::vector<std::string> inputs;
  std::optional<int> bits;
  bool quiet = false;
};

// "a float EXR", "an 8-bit PNG", "a 16-bit TIFF".
std::string Describe(const ImageFileInfo& info) {
  if (info.format == "openexr") return "a float EXR";
  return std::string(info.bits == 8 ? "an " : "a ") + std::to_string(info.bits) + "-bit " +
         (info.format == "png" ? "PNG" : "TIFF");
}

// The inputs must come from one render: the same format and depth, description and render
// attributes (the region's place aside, which the windows hold, not the attributes).
bool CheckSameRender(const std::string& name, const ImageFileInfo& info,
                     const std::string& firstName, const ImageFileInfo& first, std::string* error) {
  if (info.format != first.format || info.bits != first.bits) {
    *error = name + ": " + Describe(info) + ", but " + firstName + " is " + Describe(first) +
             " (regions of one render share a format)";
    return false;
  }
  const ImageMetadata &a = info.metadata, &b = first.metadata;
  if (a.description != b.description) {
    *error = name + ": rendered with other settings than " + firstName + " (ImageDescription \"" +
             a.description + "\" vs \"" + b.description + "\")";
    return false;
  }
  for (size_t i = 0; i < std::max(a.attributes.size(), b.attributes.size()); ++i) {
    const std::string nameA = i < a.attributes.size() ? a.attributes[i].name : "(none)";
    const std::string nameB = i < b.attributes.size() ? b.attributes[i].name : "(none)";
    const std::string valueA =
        i < a.attributes.size() ? detail::AttributeText(a.attributes[i]) : "";
    const std::string valueB =
        i < b.attributes.size() ? detail::AttributeText(b.attributes[i]) : "";
    if (nameA != nameB || valueA != valueB) {
      *error = name + ": rendered with other settings than " + firstName + " (" + nameA + " \"" +
               valueA + "\" vs " + nameB + " \"" + valueB + "\")";
      return false;
    }
  }
  return true;
}

bool SamePath(const std::string& a, const std::string& b) {
  std::error_code ec;
  return std::filesystem::exists(b, ec) && std::filesystem::equivalent(a, b, ec);
}

int RunMerge(const MergeArgs& args) {
  std::string error;
  for (const std::string& in : args.inputs)
    if (SamePath(args.output, in))
      return Fail(args.output + ": refusing to write the merged image over an input file");
  if (!CanWriteImageFormat(args.output, &error)) return Fail(error);
  const bool floatOutput = IsFloatImagePath(args.output);
  if (args.bits && floatOutput)
    return Fail("--bits: " + args.output +
                ": EXR is always written as 32-bit float; --bits applies to .png and .tif");

  std::vector<Image> images(args.inputs.size());
  std::vector<ImageFileInfo> infos(args.inputs.size());
  std::vector<RegionPart> parts;
  for (size_t i = 0; i < args.inputs.size(); ++i) {
    if (!ReadRenderedImage(args.inputs[i], &images[i], &infos[i], &error)) return Fail(error);
    if (i == 0 && !images[0].aovChannels.empty() && !floatOutput)
      return Fail(args.output + ": " + args.inputs[0] +
                  " holds AOV channels, which need an .exr output (PNG and TIFF hold only RGBA)");
    parts.push_back({args.inputs[i], &images[i]});
    // The frame and channels first: they say more than the description that differs with them.
    if (i > 0 && (!RegionFits(parts[i], parts[0], &error) ||
                  !CheckSameRender(args.inputs[i], infos[i], args.inputs[0], infos[0], &error)))
      return Fail(error);
  }
  Image frame;
  if (!AssembleRegions(parts, &frame, &error)) return Fail(error);
  images.clear();  // the inputs' memory, before the output's conversion buffers

  ImageWriteOptions writeOptions;
  // The inputs' depth when they have one (8- or 16-bit files merge into the same codes).
  writeOptions.bits = args.bits ? *args.bits : infos[0].bits == 16 ? 16 : 8;
  if (!WriteImage(args.output, frame, infos[0].metadata, writeOptions, &error)) return Fail(error);
  if (!args.quiet)
    std::fprintf(stderr, "patchlight: merged %zu images into %s (%dx%d)\n", args.inputs.size(),
                 args.output.c_str(), frame.width, frame.height);
  return 0;
}

}  // namespace

CommandRunner AddMergeCommand(CLI::App& app) {
  auto args = std::make_shared<MergeArgs>();
  CLI::App* cmd = app.add_subcommand(
      "merge",
      "Assemble region images of one render (render --region) into the full frame, bit for bit "
      "the image one render of the frame writes. The inputs share a format (EXR, or PNG/TIFF of "
      "one bit depth) and settings; overlaps must hold identical pixels, and every pixel of the "
      "frame must be covered. The output may be any format (.exr for AOVs).");
  cmd->add_option("-o,--output", args->output, "Output image; the extension picks the format")
      ->required();
  cmd->add_option("inputs", args->inputs, "Region images (EXR, PNG or TIFF from render --region)")
      ->required();
  cmd->add_option("--bits", args->bits,
                  "Bits per channel of a .png or .tif output: 8 or 16 (default: the inputs', "
                  "8 for EXR inputs)")
      ->check(CLI::IsMember(std::vector<int>{8, 16}));
  cmd->add_flag("-q,--quiet", args->quiet, "Print nothing on success");
  cmd->footer(
      "Exit status 1 when the regions do not assemble (the message names the file and the "
      "pixel), 2 for usage errors; nothing is written then.");
  return [args] { return RunMerge(*args); };
}

}  // namespace patchlight
