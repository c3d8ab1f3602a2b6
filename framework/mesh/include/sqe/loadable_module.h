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

/// The table that the module's `entry()` returns (load_module_entry), when it is the one of this
/// build: its `layout` and `version` members equal `layout` and `version` (the table's types
/// cross between the two libraries, so only the same sqe will do) and `complete(table)` holds
/// (its functions are there). Null otherwise, with the reason in `error`, naming `path`.
template <class Table, class Complete>
const Table* load_module_table(const void* address, const std::string& file, int flags, const char* entry, int layout,
                               const char* version, Complete complete, std::string& path, std::string& error) {
  using Entry = const Table* (*)();
  const auto make = reinterpret_cast<Entry>(load_module_entry(address, file, flags, entry, path, error));
  if (!make) return nullptr;
  const Table* table = make();
  if (!table || table->layout != layout || !table->version || std::string(table->version) != version ||
      !complete(*table)) {
    error = path + " is not the one of sqe " + version + " (reinstall sqe)";
    return nullptr;
  }
  return table;
}

}  // namespace sqe
