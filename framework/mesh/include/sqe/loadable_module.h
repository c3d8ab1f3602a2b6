#pragma once
// Parts of sqe that a shared build loads on first use (the petsc backend, the editor's web
// server, the figures' drawing): the shared library beside the one asking for it, so that a
// process that never uses them does not load their dependencies (PETSc and MPI; cpp-httplib and
// OpenSSL; Cairo).
#include <string>

namespace sqe {

/// The symbol `entry` of dlopen(FOLDER + file, flags), FOLDER being the folder of the shared
/// library (or program) that holds `address` (pass an object of the caller's own library, so
/// that no other object can stand in for it); `path` is set to FOLDER + file. Null, with the
/// reason in `error`, when the module does not load or has no such symbol.
void* load_module_entry(const void* address, const std::string& file, int flags, const char* entry, std::string& path,
                        std::string& error);

}  // namespace sqe
