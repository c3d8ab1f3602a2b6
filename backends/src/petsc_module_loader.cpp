#include "petsc_module_loader.h"

#include <dlfcn.h>

#include <mutex>
#include <string>

#include "sqe/errors.h"
#include "sqe/version.h"

namespace sqe {
namespace {

/// The address dladdr looks up: this file's own, so that no other object can interpose it.
const char kHere = 0;

/// The folder of the shared library this file is in ("" when dladdr cannot say).
std::string own_folder() {
  Dl_info info{};
  if (dladdr(&kHere, &info) == 0 || !info.dli_fname) return "";
  const std::string path = info.dli_fname;
  const size_t slash = path.rfind('/');
  return slash == std::string::npos ? "" : path.substr(0, slash + 1);
}

const PetscBackendModule* load_module() {
  const std::string path = own_folder() + SQE_PETSC_MODULE_FILE;
  // RTLD_GLOBAL: Open MPI's own plug-ins, loaded later, resolve MPI's symbols globally.
  void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_GLOBAL);
  if (!handle) {
    const char* why = dlerror();
    throw InvalidArgument("solver 'petsc' is not available: its module " + path + " did not load (" +
                          (why ? why : "no reason given") + ")");
  }
  using Entry = const PetscBackendModule* (*)();
  const auto entry = reinterpret_cast<Entry>(dlsym(handle, "sqe_petsc_backend_module"));
  const PetscBackendModule* module = entry ? entry() : nullptr;
  if (!module || module->layout != kPetscBackendModuleLayout || !module->version ||
      std::string(module->version) != SQE_VERSION_STRING || !module->make_solver || !module->processes ||
      !module->partitioner)
    throw InvalidArgument("solver 'petsc' is not available: " + path + " is not the petsc module of sqe " +
                          SQE_VERSION_STRING + " (reinstall sqe)");
  return module;
}

}  // namespace

const PetscBackendModule& petsc_backend_module() {
  static std::mutex mutex;
  static const PetscBackendModule* module = nullptr;
  std::lock_guard<std::mutex> lock(mutex);
  if (!module) {
    module = load_module();
    set_element_partitioner("petsc", module->partitioner());
  }
  return *module;
}

}  // namespace sqe
