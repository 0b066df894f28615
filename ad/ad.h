// Everything of the tape AD in one include: taped scalars and packets, vectors, parameter leaves,
// gradient buffers and the differentiable helpers (texture, intersection, geometry term).
#pragma once

#include "ad/backward.h"
#include "ad/float_math.h"
#include "ad/geometry_term.h"
#include "ad/gradient.h"
#include "ad/intersect.h"
#include "ad/leaf.h"
#include "ad/packet.h"
#include "ad/param.h"
#include "ad/pinhole_term.h"
#include "ad/tape.h"
#include "ad/texture.h"
#include "ad/traits.h"
#include "ad/triangle.h"
#include "ad/var.h"
#include "ad/vector.h"
