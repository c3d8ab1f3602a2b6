#pragma once
// Everything of sqe::render: figures with Cairo, glTF of results.
#include "sqe/render/render.h"
#include "sqe/render/gltf.h"
