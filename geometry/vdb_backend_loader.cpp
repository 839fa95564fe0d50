#include "geometry/vdb_backend_loader.h"

#include <dlfcn.h>

#include <stdexcept>
#include <string>
#include <vector>

#ifndef MOTIONOPT_VDB_MODULE
#error "MOTIONOPT_VDB_MODULE (the path of libmotionopt_vdb.so in the build) is not set"
#endif

namespace motionopt {
namespace {

constexpr const char* kModuleName = "libmotionopt_vdb.so";

std::string directory_of_this_binary() {
  Dl_info info{};
  if (dladdr(reinterpret_cast<void*>(&vdb_backend), &info) == 0 || info.dli_fname == nullptr)
    return {};
  const std::string path = info.dli_fname;
  const std::size_t slash = path.rfind('/');
  return slash == std::string::npos ? std::string() : path.substr(0, slash + 1);
}

const VdbBackend& open_backend() {
  std::vector<std::string> candidates;
  if (const std::string here = directory_of_this_binary(); !here.empty())
    candidates.push_back(here + kModuleName);
  candidates.emplace_back(MOTIONOPT_VDB_MODULE);
  std::string tried;
  for (const std::string& path : candidates) {
    // RTLD_LOCAL: the module's copy of our code never stands in for the caller's.
    void* module = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (module == nullptr) {
      const char* why = dlerror();  // names the file
      tried += (tried.empty() ? "" : "; ") + (why ? std::string(why) : path + ": not loadable");
      continue;
    }
    using Entry = const VdbBackend* (*)();
    auto entry = reinterpret_cast<Entry>(dlsym(module, "motionopt_vdb_backend"));
    const VdbBackend* backend = entry ? entry() : nullptr;
    if (backend == nullptr || backend->version != kVdbBackendVersion) {
      tried += (tried.empty() ? "" : "; ") + path + ": not this build's vdb module (version " +
               std::to_string(backend ? backend->version : -1) + ", expected " +
               std::to_string(kVdbBackendVersion) + ")";
      dlclose(module);
      continue;
    }
    return *backend;  // kept open for the rest of the process
  }
  throw std::runtime_error("backend \"vdb\": cannot load its module " + std::string(kModuleName) +
                           " (" + tried +
                           "); rebuild motionopt, or put the module beside the program");
}

}  // namespace

const VdbBackend& vdb_backend() {
  static const VdbBackend& backend = open_backend();  // a failure is retried on the next call
  return backend;
}

}  // namespace motionopt
