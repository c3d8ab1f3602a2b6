#include "sqe/errors.h"

namespace sqe {

std::string located(const std::string& where, const std::string& what) {
  return where.empty() ? what : where + ": " + what;
}

}  // namespace sqe
