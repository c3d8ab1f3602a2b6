#pragma once
// Everything of sqe::apps: planar, surface and volume deformation, continuous deformation,
// parametrisation, metrics.
#include "sqe/apps/beta_search.h"
#include "sqe/apps/continuous_deformation.h"
#include "sqe/apps/deformation_metrics.h"
#include "sqe/apps/option_names.h"
#include "sqe/apps/parametrization.h"
#include "sqe/apps/per_vertex_deformation.h"
#include "sqe/apps/planar_deformation.h"
#include "sqe/apps/slim_parametrization.h"
#include "sqe/apps/planar_edit_session.h"
#include "sqe/apps/surface_deformation.h"
#include "sqe/apps/volume_deformation.h"
#include "sqe/apps/volume_metrics.h"
