#pragma once
// Everything of sqe::io: mesh and handle files.
#include "sqe/io/mesh_io.h"
#include "sqe/io/handles_io.h"
#include "sqe/io/handle_paths_io.h"
#include "sqe/io/handle_regions.h"
#include "sqe/io/vtk_collection.h"
#include "sqe/io/atomic_file.h"
#include "sqe/io/file_names.h"
#include "sqe/io/sha256.h"
