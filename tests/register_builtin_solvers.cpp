// Registers the built-in solvers of sqe::backends before main() in the test programs that solve:
// <sqe/backends.h> does so in any program that includes it.
#include "sqe/backends.h"
