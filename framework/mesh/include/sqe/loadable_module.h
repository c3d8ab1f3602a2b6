#pragma once
// Parts of sqe that a shared build loads on first use (the petsc backend, the editor's web
// server): the shared library beside the one asking for it, so that a process that never uses
// them does not load their dependencies (PETSc and MPI; cpp-httplib and OpenSSL).
#include <string>

namespace sqe {

/// dlopen(FOLDER + file, flags), FOLDER being the folder of the shared library (or program)
/// that holds `address` (pass an object of the caller's own library, so that no other object
/// can stand in for it). Returns the handle, or null with dlerror()'s reason in `error`.
void* load_module_beside(const void* address, const std::string& file, int flags, std::string& error);

}  // namespace sqe
