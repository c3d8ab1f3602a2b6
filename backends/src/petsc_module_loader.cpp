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
  const PetscBackendModule* module = load_module_table<PetscBackendModule>(
      &kHere, SQE_PETSC_MODULE_FILE, RTLD_NOW | RTLD_GLOBAL, "sqe_petsc_backend_module", kPetscBackendModuleLayout,
      SQE_VERSION_STRING, [](const PetscBackendModule& m) { return m.make_solver && m.processes && m.partitioner; }, path,
      why);
  if (!module) throw InvalidArgument("solver 'petsc' is not available: its module " + why);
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
