#pragma once
// Everything of sqe::apps: planar and surface deformation, parametrisation, metrics.
#include "sqe/apps/deformation_metrics.h"
#include "sqe/apps/option_names.h"
#include "sqe/apps/parametrization.h"
#include "sqe/apps/per_vertex_deformation.h"
#include "sqe/apps/planar_deformation.h"
#include "sqe/apps/surface_deformation.h"
