#pragma once
// Everything of sqe::render: figures with Cairo.
#include "sqe/render/render.h"
