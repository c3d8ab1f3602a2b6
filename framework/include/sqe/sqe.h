#pragma once
// All of sqe: core, backends, energies, apps, io and (when built) render.
#include "sqe/apps.h"
#include "sqe/backends.h"
#include "sqe/core.h"
#include "sqe/energies.h"
#include "sqe/io.h"
#if __has_include("sqe/render.h")
#include "sqe/render.h"
#endif
