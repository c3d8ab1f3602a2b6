#pragma once
// Everything of sqe::backends; including it registers the built-in solvers.
#include "sqe/backends/builtin_solvers.h"
