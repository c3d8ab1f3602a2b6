#include "sqe/loadable_module.h"

#include <dlfcn.h>

namespace sqe {

void* load_module_entry(const void* address, const std::string& file, int flags, const char* entry, std::string& path,
                        std::string& error) {
  std::string folder;
  Dl_info info{};
  if (dladdr(address, &info) != 0 && info.dli_fname) {
    const std::string path = info.dli_fname;
    const size_t slash = path.rfind('/');
    if (slash != std::string::npos) folder = path.substr(0, slash + 1);
  }
  path = folder + file;
  dlerror();  // a reason left by an earlier call is not this one's
  void* handle = dlopen(path.c_str(), flags);
  if (!handle) {
    const char* why = dlerror();
    error = path + " did not load (" + (why ? why : "no reason given") + ")";
    return nullptr;
  }
  void* symbol = dlsym(handle, entry);
  if (!symbol) error = path + " has no " + entry;
  return symbol;
}

}  // namespace sqe
