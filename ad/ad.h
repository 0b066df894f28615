// Everything of the tape AD in one include: taped scalars and packets, vectors, parameter leaves,
// gradient buffers and the differentiable helpers (texture, intersection, geometry term).
#pragma once

#include <psdr/ad/backward.h>
#include <psdr/ad/float_math.h>
#include <psdr/ad/geometry_term.h>
#include <psdr/ad/gradient.h>
#include <psdr/ad/intersect.h>
#include <psdr/ad/leaf.h>
#include <psdr/ad/packet.h>
#include <psdr/ad/param.h>
#include <psdr/ad/pinhole_term.h>
#include <psdr/ad/tape.h>
#include <psdr/ad/texture.h>
#include <psdr/ad/traits.h>
#include <psdr/ad/triangle.h>
#include <psdr/ad/var.h>
#include <psdr/ad/vector.h>
