#pragma once
// Every energy sqe ships.
#include "sqe/energies/arap_parametrization.h"
#include "sqe/energies/deformation_gradient.h"
#include "sqe/energies/gradient_field.h"
#include "sqe/energies/linear_planar_deformation.h"
#include "sqe/energies/laplacian_editing.h"
#include "sqe/energies/lscm.h"
#include "sqe/energies/planar_arap.h"
#include "sqe/energies/spokes_rims_arap.h"
#include "sqe/energies/surface_arap.h"
#include "sqe/energies/surface_geometry.h"
#include "sqe/energies/tikhonov.h"
