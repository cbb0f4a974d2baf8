// AOVs: one representative sample per pixel, evaluated exactly at its (u,v), batched per patch.
#include "render/aov.h"

#include <glm/geometric.hpp>
#include <glm/trigonometric.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace patchlight {
namespace {

constexpr std::array<std::string_view, 6> kAovNames{"Z", "N", "P", "uv", "patch", "error"};

int ChannelCount(Aov aov) {
  switch (aov) {
    case Aov::N:
    case Aov::P:
      return 3;
    case Aov::UV:
      return 2;
    default:
      return 1;
  }
}

std::string NameList() {
  std::string out;
  for (std::string_view n : kAovNames) out += (out.empty() ? "" : ", ") + std::string(n);
  return out;
}

// The "no surface" values of one AOV's channels (see the table in aov.h).
void WriteNoHit(Aov aov, float* out) {
  switch (aov) {
    case Aov::Z:
      out[0] = std::numeric_limits<float>::infinity();
      break;
    case Aov::Patch:
      out[0] = -1.0f;
      break;
    default:
      for (int c = 0; c < ChannelCount(aov); ++c) out[c] = 0.0f;
      break;
  }
}

bool Finite(const glm::dvec3& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

}  // namespace

std::span<const std::string_view> AovNames() {
  return kAovNames;
}

std::string_view AovName(Aov aov) {
  return kAovNames[size_t(aov)];
}

bool ParseAovList(std::string_view text, std::vector<Aov>* out, std::string* error) {
  auto fail = [&](const std::string& m) {
    if (error) *error = m;
    return false;
  };
  std::vector<Aov> aovs;
  size_t start = 0;
  while (true) {
    const size_t comma = text.find(',', start);
    const std::string_view name = text.substr(
        start, comma == std::string_view::npos ? std::string_view::npos : comma - start);
    const auto it = std::find(kAovNames.begin(), kAovNames.end(), name);
    if (name.empty())
      return fail("--aov \"" + std::string(text) + "\": empty name; expected a comma-separated " +
                  "list of " + NameList());
    if (it == kAovNames.end())
      return fail("--aov: unknown AOV \"" + std::string(name) + "\"; expected some of " +
                  NameList() + " (comma-separated)");
    const Aov aov = Aov(it - kAovNames.begin());
    if (std::find(aovs.begin(), aovs.end(), aov) != aovs.end())
      return fail("--aov: \"" + std::string(name) + "\" is listed twice");
    aovs.push_back(aov);
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  *out = std::move(aovs);
  return true;
}

std::vector<std::string> AovChannelNames(std::span<const Aov> aovs) {
  std::vector<std::string> names;
  for (Aov aov : aovs) {
    switch (aov) {
      case Aov::Z:
        names.push_back("Z");
        break;
      case Aov::N:
        names.insert(names.end(), {"N.x", "N.y", "N.z"});
        break;
      case Aov::P:
        names.insert(names.end(), {"P.x", "P.y", "P.z"});
        break;
      case Aov::UV:
        names.insert(names.end(), {"uv.u", "uv.v"});
        break;
      case Aov::Patch:
        names.push_back("patch");
        break;
      case Aov::Error:
        names.push_back("error");
        break;
    }
  }
  return names;
}

bool AovsSupported(const RenderOptions& options, std::string* error) {
  const auto& a = options.aovs;
  for (size_t i = 0; i < a.size(); ++i) {
    if (std::find(a.begin() + i + 1, a.end(), a[i]) != a.end()) {
      if (error) *error = "AOV \"" + std::string(AovName(a[i])) + "\" is listed twice";
      return false;
    }
  }
  if (std::find(a.begin(), a.end(), Aov::Error) != a.end() && options.mode != RenderMode::Error) {
    if (error)
      *error =
          "the \"error\" AOV needs the error mode (--mode error): it is the angle between the "
          "mode's mesh normal and the exact one";
    return false;
  }
  return true;
}

AovSetup MakeAovSetup(const Scene& scene, const RenderOptions& options, const ShadingSetup& shading,
                      Image* image) {
  AovSetup s;
  s.aovs = options.aovs;
  s.shading = &shading;
  for (Aov aov : s.aovs) {
    s.offset.push_back(s.channels);
    s.channels += ChannelCount(aov);
  }
  int base = 0;
  for (const SceneObject& obj : scene.objects) {
    s.patchBase.push_back(base);
    base += obj.surface->NumPatches();
  }
  image->aovChannels = AovChannelNames(s.aovs);
  image->aov.clear();
  if (s.channels == 0) return s;
  // Every pixel starts as "no surface"; tiles overwrite the pixels they own.
  std::vector<float> noHit(size_t(s.channels));
  for (size_t i = 0; i < s.aovs.size(); ++i) WriteNoHit(s.aovs[i], &noHit[s.offset[i]]);
  const size_t pixels = size_t(image->width) * image->height;
  image->aov.resize(pixels * s.channels);
  for (size_t p = 0; p < pixels; ++p)
    std::copy(noHit.begin(), noHit.end(), image->aov.begin() + p * s.channels);
  return s;
}

void WriteTileAovs(const TileSamples& samples, std::span<const DicedPatch* const> patches,
                   const AovSetup& setup, AovScratch& sc, int x0, int y0, int x1, int y1,
                   Image* image) {
  if (setup.channels == 0) return;
  const SampleRegion& r = samples.region;
  const int spp = r.SamplesPerPixel();
  const size_t nch = size_t(setup.channels);

  // 1. Each pixel's representative sample: the hit nearest the pixel centre. samples.x, .y
  //    hold each sample's offset inside its pixel, [0,1)² (whatever rasterizer.h's comment
  //    says), so the centre is (½, ½) for every pixel. Pixels without a hit keep the
  //    "no surface" values.
  sc.picks.clear();
  sc.sample.clear();
  for (int py = y0; py < y1; ++py) {
    for (int px = x0; px < x1; ++px) {
      const size_t first = (size_t(py - r.y0) * r.width + size_t(px - r.x0)) * spp;
      size_t best = SIZE_MAX;
      float bestD2 = std::numeric_limits<float>::infinity();
      for (int s = 0; s < spp; ++s) {
        const size_t k = first + size_t(s);
        if (samples.id[k] == kNoHit) continue;
        const float dx = samples.x[k] - 0.5f, dy = samples.y[k] - 0.5f;
        const float d2 = dx * dx + dy * dy;
        if (d2 < bestD2) {
          bestD2 = d2;
          best = k;
        }
      }
      if (best == SIZE_MAX) {
        // A tile pixel is written by this tile only; reset it (the image may be reused).
        float* out = &image->aov[(size_t(py) * image->width + px) * nch];
        for (size_t i = 0; i < setup.aovs.size(); ++i)
          WriteNoHit(setup.aovs[i], out + setup.offset[i]);
        continue;
      }
      sc.picks.push_back((uint64_t(samples.id[best]) << 32) | sc.sample.size());
      sc.sample.push_back(uint32_t(best));
    }
  }
  // The image pixel of sample k (its sample pixel, offset by the region's corner).
  auto pixelOf = [&](uint32_t k, int* px, int* py) {
    const size_t p = size_t(k) / spp;
    *px = r.x0 + int(p % size_t(r.width));
    *py = r.y0 + int(p / size_t(r.width));
  };

  // 2. Group by patch (the id in the high bits) and evaluate each group in one batch.
  std::sort(sc.picks.begin(), sc.picks.end());
  const ShadingSetup& shading = *setup.shading;
  const Camera& camera = *shading.camera;
  const Scene& scene = *shading.scene;
  size_t b = 0;
  while (b < sc.picks.size()) {
    const uint32_t id = uint32_t(sc.picks[b] >> 32);
    size_t e = b;
    while (e < sc.picks.size() && uint32_t(sc.picks[e] >> 32) == id) ++e;
    const DicedPatch& dp = *patches[id];
    const SceneObject& obj = scene.objects[dp.object];
    const size_t count = e - b;
    sc.uv.resize(count);
    sc.eval.resize(count);
    for (size_t i = 0; i < count; ++i) {
      const uint32_t k = sc.sample[uint32_t(sc.picks[b + i])];
      sc.uv[i] = glm::dvec2(samples.u[k], samples.v[k]);
    }
    obj.surface->Evaluate(dp.patch, sc.uv, sc.eval);
    const glm::dmat3& nm = shading.normalFromObject[dp.object];
    const ShadingMesh* mesh =
        size_t(dp.object) < shading.meshes.size() ? &shading.meshes[dp.object] : nullptr;
    for (size_t i = 0; i < count; ++i) {
      const uint32_t k = sc.sample[uint32_t(sc.picks[b + i])];
      int px = 0, py = 0;
      pixelOf(k, &px, &py);
      float* out = &image->aov[(size_t(py) * image->width + px) * nch];
      const SurfaceSample& s = sc.eval[i];
      const glm::dvec3 P = glm::dvec3(obj.worldFromObject * glm::dvec4(s.P, 1.0));
      // Exact normal to world by the inverse transpose, N_world ∝ (M⁻¹)ᵀ·N; the model's
      // orientation as the user stated it (flipNormals), not turned toward the viewer.
      const glm::dvec3 exact = nm * s.N;
      const double len = glm::length(exact);
      const bool defined = s.normalDefined && Finite(exact) && len > 0.0;
      glm::dvec3 N = defined ? exact / len : glm::dvec3(0.0);
      if (obj.flipNormals) N = -N;
      for (size_t a = 0; a < setup.aovs.size(); ++a) {
        float* o = out + setup.offset[a];
        switch (setup.aovs[a]) {
          case Aov::Z:
            // Depth = −z_camera of the evaluated point.
            o[0] = float(-camera.CameraFromWorld(P).z);
            break;
          case Aov::N:
            for (int c = 0; c < 3; ++c) o[c] = float(N[c]);
            break;
          case Aov::P:
            for (int c = 0; c < 3; ++c) o[c] = float(P[c]);
            break;
          case Aov::UV:
            o[0] = float(sc.uv[i].x);
            o[1] = float(sc.uv[i].y);
            break;
          case Aov::Patch:
            o[0] = float(setup.patchBase[dp.object] + dp.patch);
            break;
          case Aov::Error: {
            // The angle the heat map shows: mesh normal vs exact, both to world; 0 where
            // either is missing (measure zero) or the lookup finds no triangle.
            double angle = 0.0;
            MeshPoint mp;
            if (defined && mesh && mesh->external) {
              if (auto n = mesh->external->NormalAt(dp.patch, sc.uv[i]))
                angle = ErrorAngleDegrees(nm * *n, exact);
            } else if (defined && mesh && !mesh->mesh.positions.empty() &&
                       LookupMesh(*mesh, dp.patch, sc.uv[i], &mp))
              angle = ErrorAngleDegrees(nm * MeshNormalAt(*mesh, mp), exact);
            o[0] = std::isfinite(angle) ? float(angle) : 0.0f;
            break;
          }
        }
      }
    }
    b = e;
  }
}

}  // namespace patchlight
