// The OpenImageIO module: found and loaded in the build tree, refused with a one-line message
// naming the file and the module when it is missing, never loaded (nor linked) by a program
// that writes PNG or EXR (EXR goes through the OpenEXR module, render/io/exr_module.h), and
// TIFF still written through it.
#include "render/io/oiio_module.h"
#include "render/io/exr_module.h"
#include "render/io/image_io.h"
#include "tests/test_output.h"

#include <gtest/gtest.h>

#include <sys/wait.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

namespace patchlight {
namespace {

namespace fs = std::filesystem;

// unit_tests lives in build/tests, not next to the module: point the loader at the build's
// module unless the environment already does (ctest sets it too, tests/CMakeLists.txt), so a
// direct run of the binary finds it as well. Registered before main, run before any test.
class ModuleEnvironment : public testing::Environment {
 public:
  void SetUp() override { setenv(kOiioModuleEnv, PATCHLIGHT_TEST_OIIO_MODULE, 0); }
};
[[maybe_unused]] testing::Environment* const kModuleEnvironment =
    testing::AddGlobalTestEnvironment(new ModuleEnvironment);

using test::FreshDir;

std::string FileText(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(f), {});
}

// A path in single quotes for the shell (test paths hold no quote). Built with append: GCC 12's
// -Wrestrict misfires on literal + std::string&& chains.
std::string Q(const std::string& path) {
  std::string q = "'";
  q.append(path).append("'");
  return q;
}
std::string Q(const fs::path& path) {
  return Q(path.string());
}

// Runs a shell command, stdout and stderr into `output`; returns the exit status.
int RunShell(const std::string& command, const fs::path& output) {
  const int status =
      std::system(std::string(command).append(" >").append(Q(output)).append(" 2>&1").c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

const std::string kProgram = PATCHLIGHT_TEST_PROGRAM;

TEST(OiioModuleTest, LoadsInTheBuildTree) {
  std::string error;
  const OiioModule* module = LoadOiioModule(&error);
  ASSERT_NE(module, nullptr) << error;
  int w = 0, h = 0;
  EXPECT_TRUE(module->TextSize("0.25", 16, "DejaVuSans", &w, &h));
  EXPECT_GT(w, 0);
  EXPECT_GT(h, 0);
  // The same object on every call (loaded once).
  EXPECT_EQ(LoadOiioModule(&error), module);
}

TEST(OiioModuleTest, AMissingOrForeignFileIsRefusedWithItsPath) {
  const fs::path dir = FreshDir("oiio_module_missing");
  std::string error;
  const std::string missing = (dir / "nowhere" / kOiioModuleFile).string();
  EXPECT_EQ(detail::LoadOiioModuleFrom(missing, &error), nullptr);
  EXPECT_NE(error.find(missing), std::string::npos) << error;
  EXPECT_NE(error.find("OpenImageIO module"), std::string::npos) << error;
  // A file that is not a shared object: dlopen's reason, in one line.
  const fs::path text = dir / "fake.so";
  std::ofstream(text) << "not an ELF file\n";
  error.clear();
  EXPECT_EQ(detail::LoadOiioModuleFrom(text.string(), &error), nullptr);
  EXPECT_NE(error.find("cannot be loaded"), std::string::npos) << error;
  EXPECT_EQ(error.find('\n'), std::string::npos) << error;
  // The search list: next to the program first, the compiled-in install folder last.
  const std::vector<std::string> candidates = detail::OiioModuleCandidates();
  ASSERT_GE(candidates.size(), 2u);
  EXPECT_EQ(fs::path(candidates.front()).filename(), kOiioModuleFile);
  EXPECT_EQ(fs::path(candidates.front()).parent_path(),
            fs::read_symlink("/proc/self/exe").parent_path());
}

// `variable`=none.so patchlight render ... -o (no module where the variable points).
std::string RenderWithout(const char* variable, const fs::path& dir) {
  return std::string(variable)
      .append("=")
      .append(Q(dir / "none.so"))
      .append(" ")
      .append(Q(kProgram))
      .append(" render builtin:teapot --size 24x16 -q -o ");
}

// Non-zero exit, one line naming the output, the module and the variable; no file left.
void ExpectRefused(const fs::path& dir, const std::string& render, const std::string& image,
                   const char* moduleFile, const char* variable) {
  SCOPED_TRACE(image);
  const fs::path out = dir / image;
  const fs::path log = dir / (image + ".log");
  EXPECT_NE(RunShell(render + Q(out), log), 0);
  const std::string message = FileText(log);
  EXPECT_NE(message.find("cannot write " + Q(out)), std::string::npos) << message;
  EXPECT_NE(message.find(moduleFile), std::string::npos) << message;
  EXPECT_NE(message.find(variable), std::string::npos) << message;
  EXPECT_EQ(std::count(message.begin(), message.end(), '\n'), 1) << message;
  EXPECT_FALSE(fs::exists(out));
  fs::remove(log);
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 0);
}

TEST(OiioModuleTest, WithoutTheModuleTiffFailsAndPngAndExrWork) {
  const fs::path dir = FreshDir("oiio_module_cli");
  const std::string render = RenderWithout(kOiioModuleEnv, dir);
  ExpectRefused(dir, render, "out.tif", kOiioModuleFile, kOiioModuleEnv);
  // PNG needs no module, EXR only the OpenEXR one.
  EXPECT_EQ(RunShell(render + Q(dir / "out.png"), dir / "png.log"), 0) << FileText(dir / "png.log");
  EXPECT_GT(fs::file_size(dir / "out.png"), 0u);
  EXPECT_EQ(RunShell(render + Q(dir / "out.exr"), dir / "exr.log"), 0) << FileText(dir / "exr.log");
  EXPECT_GT(fs::file_size(dir / "out.exr"), 0u);
}

TEST(OiioModuleTest, WithoutTheOpenExrModuleExrFailsAndTheRestWorks) {
  const fs::path dir = FreshDir("oiio_module_cli_exr");
  const std::string render = RenderWithout(kExrModuleEnv, dir);
  ExpectRefused(dir, render, "out.exr", kExrModuleFile, kExrModuleEnv);
  EXPECT_EQ(RunShell(render + Q(dir / "out.tif"), dir / "tif.log"), 0) << FileText(dir / "tif.log");
  EXPECT_GT(fs::file_size(dir / "out.tif"), 0u);
}

TEST(OiioModuleTest, APngRenderNeitherLinksNorLoadsOpenImageIO) {
  const fs::path dir = FreshDir("oiio_module_ldd");
  // Linked: ldd lists every shared library the program needs at startup.
  ASSERT_EQ(RunShell("ldd " + Q(kProgram), dir / "ldd.log"), 0);
  const std::string ldd = FileText(dir / "ldd.log");
  EXPECT_EQ(ldd.find("OpenImageIO"), std::string::npos) << ldd;
  // Loaded: the dynamic loader's own log of every object it opens (LD_DEBUG=files), for a PNG
  // render with the module available next to the program.
  // LD_DEBUG_OUTPUT=<prefix> logs to <prefix>.<pid>.
  auto traced = [&](const char* log, const char* image) {
    return std::string("LD_DEBUG=files LD_DEBUG_OUTPUT=")
        .append(Q(dir / log))
        .append(" ")
        .append(Q(kProgram))
        .append(" render builtin:teapot --size 24x16 -q -o ")
        .append(Q(dir / image));
  };
  const std::string command = traced("ld", "a.png");
  ASSERT_EQ(RunShell(command, dir / "run.log"), 0) << FileText(dir / "run.log");
  std::string loaded;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().filename().string().rfind("ld.", 0) == 0) loaded += FileText(e.path());
  ASSERT_NE(loaded.find("libtbb"), std::string::npos) << "LD_DEBUG wrote no log";
  EXPECT_EQ(loaded.find("OpenImageIO"), std::string::npos);
  EXPECT_EQ(loaded.find(kOiioModuleFile), std::string::npos);
  // An EXR loads the OpenEXR module (and OpenEXR) found next to the program, not OpenImageIO;
  // a TIFF loads this module (which brings OpenImageIO).
  auto loadedFor = [&](const char* log, const char* image) {
    const std::string command = std::string("env -u ")
                                    .append(kOiioModuleEnv)
                                    .append(" -u ")
                                    .append(kExrModuleEnv)
                                    .append(" ")
                                    .append(traced(log, image));
    EXPECT_EQ(RunShell(command, dir / (std::string(log) + "run.log")), 0)
        << FileText(dir / (std::string(log) + "run.log"));
    std::string text;
    for (const auto& e : fs::directory_iterator(dir))
      if (e.path().filename().string().rfind(std::string(log) + ".", 0) == 0)
        text += FileText(e.path());
    return text;
  };
  const std::string loadedExr = loadedFor("ex", "a.exr");
  EXPECT_NE(loadedExr.find(kExrModuleFile), std::string::npos);
  EXPECT_NE(loadedExr.find("libOpenEXR"), std::string::npos);
  EXPECT_EQ(loadedExr.find("OpenImageIO"), std::string::npos);
  EXPECT_EQ(loadedExr.find(kOiioModuleFile), std::string::npos);
  const std::string loadedTiff = loadedFor("ti", "a.tif");
  EXPECT_NE(loadedTiff.find(kOiioModuleFile), std::string::npos);
  EXPECT_NE(loadedTiff.find("OpenImageIO"), std::string::npos);
}

TEST(OiioModuleTest, ExrAndTiffAreWrittenThroughIt) {
  const fs::path dir = FreshDir("oiio_module_write");
  // The pre-flight check agrees (the module is there); an unknown extension is refused.
  std::string why;
  EXPECT_TRUE(CanWriteImageFormat((dir / "a.exr").string(), &why)) << why;
  EXPECT_TRUE(CanWriteImageFormat((dir / "a.PNG").string(), &why)) << why;
  EXPECT_FALSE(CanWriteImageFormat((dir / "a.jpg").string(), &why));
  EXPECT_NE(why.find("a.jpg"), std::string::npos) << why;
  Image img{3, 2, PixelBuffer(24, 0.5f)};
  img.aovChannels = {"Z"};
  img.aov = {1, 2, 3, 4, 5, 6};
  std::string error;
  ASSERT_TRUE(WriteImage((dir / "a.exr").string(), img, {}, &error)) << error;
  std::vector<float> z;
  int w = 0, h = 0;
  const std::vector<std::string> names{"Z"};
  ASSERT_TRUE(ReadImageChannels((dir / "a.exr").string(), names, &w, &h, &z, &error)) << error;
  EXPECT_EQ(z, img.aov);
  img.aovChannels.clear();
  img.aov.clear();
  for (const char* name : {"a.tif", "a.tiff"}) {
    ASSERT_TRUE(WriteImage((dir / name).string(), img, {}, ImageWriteOptions{.bits = 16}, &error))
        << error;
    Image back;
    ASSERT_TRUE(ReadImage((dir / name).string(), &back, &error)) << error;
    EXPECT_EQ(back.width, 3);
    // sRGB(0.5/0.5 = 1) = 1 at 16 bits: 65535/65535, exact.
    EXPECT_EQ(back.rgba[0], 1.0f) << name;
  }
}

}  // namespace
}  // namespace patchlight
