// The OpenEXR module's loader: patchlight_exr.so through the shared module search
// (surfaces/dynamic_module.h).
#include "render/io/exr_module.h"

#include "surfaces/dynamic_module.h"

namespace patchlight {
namespace {

const detail::DynamicModuleSpec& Spec() {
  static const detail::DynamicModuleSpec spec = detail::DynamicModuleSpecFor<ExrModule>(
      kExrModuleFile, kExrModuleEntry, kExrModuleEnv, kExrModuleVersion,
      std::string("patchlight's OpenEXR module ") + kExrModuleFile);
  return spec;
}

}  // namespace

namespace detail {

std::vector<std::string> ExrModuleCandidates() {
  return DynamicModuleCandidates(Spec());
}

const ExrModule* LoadExrModuleFrom(const std::string& path, std::string* error) {
  return static_cast<const ExrModule*>(LoadDynamicModuleFrom(Spec(), path, error));
}

}  // namespace detail

const ExrModule* LoadExrModule(std::string* error) {
  static detail::DynamicModuleState state;
  return static_cast<const ExrModule*>(LoadDynamicModule(Spec(), &state, error));
}

}  // namespace patchlight
