#include "petsc_module_loader.h"

#include <dlfcn.h>

#include <mutex>
#include <string>

#include "sqe/errors.h"
#include "sqe/loadable_module.h"
#include "sqe/version.h"

namespace sqe {
namespace {

/// The address the module's folder is found from: this file's own, so that no other object can
/// interpose it.
const char kHere = 0;

const PetscBackendModule* load_module() {
  std::string path, why;
  // RTLD_GLOBAL: Open MPI's own plug-ins, loaded later, resolve MPI's symbols globally.
  using Entry = const PetscBackendModule* (*)();
  const auto entry = reinterpret_cast<Entry>(
      load_module_entry(&kHere, SQE_PETSC_MODULE_FILE, RTLD_NOW | RTLD_GLOBAL, "sqe_petsc_backend_module", path, why));
  if (!entry) throw InvalidArgument("solver 'petsc' is not available: its module " + why);
  const PetscBackendModule* module = entry();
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
